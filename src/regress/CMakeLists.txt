# The regression suite: a manifest of utterances x emotions rendered through the pipeline and compared with
# golden timing.json files and stroke frames (docs/regression.md).
add_library(gesture_regress STATIC suite.cc regress.cc)
target_include_directories(gesture_regress PUBLIC "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(gesture_regress PUBLIC gesture_report gesture_pipeline gesture_golden gesture_render gesture_image
                      gesture_core nlohmann_json::nlohmann_json)
