# The BERT sentence encoder (all-MiniLM-L6-v2 family): WordPiece tokenizer (ICU for Unicode properties and
# normalization) and the Eigen encoder, exposed as the "bert" sentence provider.
find_package(ICU REQUIRED COMPONENTS uc)
add_library(gesture_bert STATIC wordpiece.cc packed_linear.cc bert_model.cc bert_encoder.cc)
# acc += w * x as one fused multiply-add where the target has FMA (ISO -std=c++20 turns contraction off).
set_source_files_properties(packed_linear.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=fast)
target_link_libraries(gesture_bert PUBLIC gesture_text gesture_tensor gesture_core Eigen3::Eigen
                      PRIVATE ICU::uc nlohmann_json::nlohmann_json)
gesture_eigen_target(gesture_bert)
