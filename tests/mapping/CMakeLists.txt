gesture_add_test(mapping grid LIBS gesture_mapping nlohmann_json::nlohmann_json)
gesture_add_test(mapping compare LIBS gesture_mapping nlohmann_json::nlohmann_json)
gesture_add_test(mapping tile_video LIBS gesture_mapping gesture_render)
