# Goldens: a timing report judged against a band and compared with a golden timing.json, and low-resolution
# frames compared with a golden PNG. GL-free: `gesture check` and the regression runner use it.
add_library(gesture_golden STATIC timing_compare.cc frame_compare.cc check.cc)
target_link_libraries(gesture_golden PUBLIC gesture_report gesture_image gesture_core nlohmann_json::nlohmann_json)
