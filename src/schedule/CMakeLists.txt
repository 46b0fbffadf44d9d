# gesture_schedule: predictions + word timings + emotion + library -> Timeline (stroke alignment, overlaps, idle
# layer), its sampler, and JSON / BML / WebVTT exports.
add_library(gesture_schedule STATIC timeline.cc beat_layer.cc export.cc overrides.cc span_index.cc)
target_link_libraries(gesture_schedule PUBLIC gesture_report gesture_animation gesture_text gesture_core nlohmann_json::nlohmann_json)
