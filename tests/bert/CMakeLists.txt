gesture_add_test(bert wordpiece LIBS gesture_bert)
gesture_add_test(bert packed_linear LIBS gesture_bert)
gesture_add_test(bert bert_model LIBS gesture_bert nlohmann_json::nlohmann_json)
gesture_add_test(bert bert_encoder LIBS gesture_bert nlohmann_json::nlohmann_json)

# Latency of one 40-word sentence with the all-MiniLM-L6-v2 shape on random weights (not a ctest):
#   cmake -DGESTURE_BUILD_BENCHMARKS=ON [-DGESTURE_PREDICTOR_ARCH_FLAGS=-march=native], then tests/bert/bert_bench.
if(GESTURE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bert_bench bert_bench.cc)
  target_link_libraries(bert_bench PRIVATE gesture_bert benchmark::benchmark)
endif()

if(TARGET gesture)
  gesture_add_test(bert cmd_embeddings LIBS gesture_core nlohmann_json::nlohmann_json)
  target_compile_definitions(test_bert_cmd_embeddings PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
  add_dependencies(test_bert_cmd_embeddings gesture)
endif()
