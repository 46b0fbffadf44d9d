# End-to-end tests of the gesture executable (the real CLI on the shipped robot, library and baseline).
gesture_add_test(cli render LIBS gesture_render gesture_core nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_render PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_cli_render gesture)
gesture_add_test(cli commands LIBS gesture_core nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_commands PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_cli_commands gesture)
