# Synchrony metrics: audio onsets, motion beats, BEAT/EMAGE Beat Consistency and AIST++ BeatAlign. GL-free.
add_library(gesture_sync_metrics STATIC onsets.cc motion_beats.cc scores.cc)
target_include_directories(gesture_sync_metrics PUBLIC "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(gesture_sync_metrics PUBLIC gesture_core)
