add_library(gesture_check STATIC stroke.cc timing_report.cc calibrate.cc)
target_link_libraries(gesture_check PUBLIC gesture_render gesture_sim gesture_animation gesture_core nlohmann_json::nlohmann_json)
