gesture_add_test(predictor perceiver LIBS gesture_predictor)
gesture_add_test(predictor row_math LIBS gesture_predictor)
gesture_add_test(predictor model_io LIBS gesture_predictor)
gesture_add_test(predictor predictor LIBS gesture_predictor)
gesture_add_test(predictor lexical_baseline LIBS gesture_predictor)
gesture_add_test(predictor input_encoder LIBS gesture_predictor)
gesture_add_test(predictor prediction_json LIBS gesture_predictor)
gesture_add_test(predictor config LIBS gesture_predictor)
gesture_add_test(predictor threads LIBS gesture_predictor)
if(TARGET gesture)
  gesture_add_test(predictor cmd_predict LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(test_predictor_cmd_predict PRIVATE GESTURE_BIN="$<TARGET_FILE:gesture>")
  add_dependencies(test_predictor_cmd_predict gesture)
endif()

# Latency benchmark (not a ctest): cmake -DGESTURE_BUILD_BENCHMARKS=ON, then run tests/predictor/predictor_bench.
if(GESTURE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(predictor_bench predictor_bench.cc)
  target_link_libraries(predictor_bench PRIVATE gesture_predictor benchmark::benchmark)
endif()

# The engine compiled again with Eigen's runtime allocation check (asserts on): Forward must not allocate.
set(_engine_sources perceiver_weights perceiver_model perceiver_state perceiver_forward perceiver_scheduler
  perceiver_reference perceiver_flops row_math config)
list(TRANSFORM _engine_sources PREPEND "${PROJECT_SOURCE_DIR}/src/predictor/")
list(TRANSFORM _engine_sources APPEND ".cc")
add_executable(test_predictor_perceiver_no_malloc perceiver_no_malloc_test.cc ${_engine_sources})
target_compile_definitions(test_predictor_perceiver_no_malloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(test_predictor_perceiver_no_malloc PRIVATE -UNDEBUG)
target_include_directories(test_predictor_perceiver_no_malloc PRIVATE "${PROJECT_SOURCE_DIR}/src" "${PROJECT_SOURCE_DIR}/tests")
gesture_eigen_target(test_predictor_perceiver_no_malloc)  # the engine's architecture flags
target_link_libraries(test_predictor_perceiver_no_malloc PRIVATE gesture_gemm gesture_text gesture_core Eigen3::Eigen
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(test_predictor_perceiver_no_malloc PRIVATE OpenMP::OpenMP_CXX)
endif()
gtest_discover_tests(test_predictor_perceiver_no_malloc PROPERTIES LABELS "predictor" DISCOVERY_TIMEOUT 60)
