# The gesture predictor: Perceiver inference engine (Eigen + gesture_gemm), safetensors weights, lexical baseline.
add_library(gesture_predictor STATIC config.cc perceiver_weights.cc perceiver_model.cc perceiver_state.cc
            perceiver_forward.cc perceiver_scheduler.cc perceiver_reference.cc perceiver_flops.cc row_math.cc model_io.cc
            predictor.cc lexical_baseline.cc prediction_json.cc input_encoder.cc threads.cc)
target_link_libraries(gesture_predictor PUBLIC gesture_gemm gesture_bert gesture_tensor gesture_text gesture_core Eigen3::Eigen nlohmann_json::nlohmann_json)
# Eigen's matrix products and the per-word attention loops use OpenMP threads (Eigen::setNbThreads).
gesture_eigen_target(gesture_predictor)
