# The main job as one function (RenderJob in, render folder + RenderOutputs out), with staged outputs.
add_library(gesture_pipeline STATIC bench_pipeline.cc lag_calibration.cc render_job.cc render_resources.cc
            renderer_pool.cc render_stats.cc speech_beats.cc staging.cc trajectory_streams.cc verified_timeline.cc)
target_link_libraries(gesture_pipeline PUBLIC gesture_report gesture_check gesture_render gesture_sim gesture_schedule
                      gesture_animation gesture_interchange gesture_predictor gesture_speech gesture_text
                      gesture_beats gesture_sync_metrics gesture_review gesture_image gesture_core
                      nlohmann_json::nlohmann_json)
