# Goldens: read timing.json back, evaluate its bands, compare it with a golden timing.json, and compare
# low-resolution frames with a golden PNG. GL-free: `gesture check` and the regression runner use it.
add_library(gesture_golden STATIC bands.cc timing_file.cc timing_compare.cc frame_compare.cc check.cc)
target_include_directories(gesture_golden PUBLIC "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(gesture_golden PUBLIC gesture_image gesture_core nlohmann_json::nlohmann_json)
