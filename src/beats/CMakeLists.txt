# Beat events of an utterance (audio onsets, stressed syllables, word timings) for the scheduler's beat layer.
# GL-free.
add_library(gesture_beats STATIC beat_events.cc)
target_include_directories(gesture_beats PUBLIC "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(gesture_beats PUBLIC gesture_sync_metrics gesture_core)
