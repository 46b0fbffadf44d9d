# ICU: Unicode normalization and case folding of words before the word-vector lookup (word_fold.h).
find_package(ICU REQUIRED COMPONENTS uc)
add_library(gesture_text STATIC words.cc sentences.cc word_vectors.cc wink_convert.cc sentence_encoder.cc markup.cc word_fold.cc)
target_link_libraries(gesture_text PUBLIC gesture_report gesture_core PRIVATE ICU::uc nlohmann_json::nlohmann_json)
