# Review outputs of a render: review.html (self-contained page: video, timeline, offsets table, summary) and
# timeline.png (the same timeline as a still). GL-free: reads a render folder's JSON files.
add_library(gesture_review STATIC review.cc review_beats.cc review_data.cc review_html.cc timeline_image.cc
                                  timeline_layout.cc)
target_include_directories(gesture_review PUBLIC "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(gesture_review PUBLIC gesture_report gesture_image gesture_core nlohmann_json::nlohmann_json)
