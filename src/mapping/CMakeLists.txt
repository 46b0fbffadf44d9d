# Mapping prototyping: the emotion x bin grid of a mapping and the A/B comparison of two mappings, on top of
# the pipeline; ffmpeg tiles their videos.
add_library(gesture_mapping STATIC grid.cc compare.cc tile_video.cc)
target_link_libraries(gesture_mapping PUBLIC gesture_report gesture_pipeline gesture_check gesture_predictor gesture_animation
                      gesture_image gesture_core nlohmann_json::nlohmann_json)
