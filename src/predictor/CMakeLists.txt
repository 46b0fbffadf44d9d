# The gesture predictor: Perceiver inference engine (Eigen), safetensors weights, lexical baseline.
add_library(gesture_predictor STATIC config.cc perceiver.cc model_io.cc predictor.cc lexical_baseline.cc
            prediction_json.cc input_encoder.cc)
target_link_libraries(gesture_predictor PUBLIC gesture_bert gesture_tensor gesture_text gesture_core Eigen3::Eigen nlohmann_json::nlohmann_json)
# Eigen's matrix products use OpenMP threads (Eigen::setNbThreads) when it is available; the per-word attention
# loops do too.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(gesture_predictor PUBLIC OpenMP::OpenMP_CXX)
endif()
# The default build stays portable (x86-64 baseline, SSE2). Set e.g. -DGESTURE_PREDICTOR_ARCH_FLAGS=-march=native
# to let Eigen use AVX2/FMA on the machine that runs it (benchmarks).
set(GESTURE_PREDICTOR_ARCH_FLAGS "" CACHE STRING "Extra compiler flags for the predictor engine, e.g. -march=native")
if(GESTURE_PREDICTOR_ARCH_FLAGS)
  separate_arguments(_gesture_predictor_arch UNIX_COMMAND "${GESTURE_PREDICTOR_ARCH_FLAGS}")
  target_compile_options(gesture_predictor PUBLIC ${_gesture_predictor_arch})
endif()
