# Batch runs: a JSON Lines manifest of renders, sharded across processes/array tasks, with resumable outputs and
# a batch.json report per run (docs/batch.md).
# gesture_batch_data (GL-free): manifest parsing, shard selection, batch.json reports, merging, the resume check,
# the output folder lock.
add_library(gesture_batch_data STATIC manifest.cc shard.cc report.cc output_folder.cc)
target_link_libraries(gesture_batch_data PUBLIC gesture_report gesture_speech gesture_core nlohmann_json::nlohmann_json)
# gesture_batch: prepares and renders the items through the pipeline, in forked render processes.
add_library(gesture_batch STATIC run_batch.cc)
target_link_libraries(gesture_batch PUBLIC gesture_report gesture_batch_data gesture_pipeline gesture_render gesture_check
                      gesture_predictor gesture_core)
