add_library(gesture_text STATIC words.cc)
target_link_libraries(gesture_text PUBLIC gesture_core)
