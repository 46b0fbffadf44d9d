add_library(gesture_check STATIC stroke.cc stroke_meter.cc measure.cc calibrate.cc pixel_pose.cc video_check.cc)
target_link_libraries(gesture_check PUBLIC gesture_report gesture_render gesture_sim gesture_animation gesture_sync_metrics
                      gesture_speech gesture_image gesture_core nlohmann_json::nlohmann_json
                      PRIVATE Eigen3::Eigen)
