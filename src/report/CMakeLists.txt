# The render folder's formats that are read back: timing.json (TimingReport, one writer and one reader), the
# read-back parts of timeline.json, the timing bands and the stroke search window. GL-free: core and JSON only.
add_library(gesture_report STATIC bands.cc timing_report.cc timeline_file.cc)
target_link_libraries(gesture_report PUBLIC gesture_core nlohmann_json::nlohmann_json)
