add_library(gesture_text STATIC words.cc sentences.cc word_vectors.cc wink_convert.cc sentence_encoder.cc)
target_link_libraries(gesture_text PUBLIC gesture_core PRIVATE nlohmann_json::nlohmann_json)
