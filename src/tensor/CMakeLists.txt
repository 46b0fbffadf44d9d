# Tensor files: the safetensors reader/writer shared by the predictor and the BERT sentence encoder.
add_library(gesture_tensor STATIC safetensors.cc)
target_link_libraries(gesture_tensor PUBLIC gesture_core PRIVATE nlohmann_json::nlohmann_json)
