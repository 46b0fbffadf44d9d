# Batch runs: manifest parsing, sharding, reports and merging (GL-free), and `gesture batch` end to end.
gesture_add_test(batch manifest LIBS gesture_batch_data)
gesture_add_test(batch shard LIBS gesture_batch_data)
gesture_add_test(batch report LIBS gesture_batch_data)
gesture_add_test(batch run_batch LIBS gesture_batch gesture_batch_data gesture_core nlohmann_json::nlohmann_json)
target_compile_definitions(test_batch_run_batch PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_batch_run_batch gesture)
# Signals and kill -9 over the real binary, then resume (a few seconds a case); the seeded random loop is `slow`.
foreach(name run_batch_faults run_batch_fault_loop)
  if(name STREQUAL run_batch_fault_loop)
    gesture_add_test(batch ${name} LIBS gesture_core nlohmann_json::nlohmann_json LABELS slow)
  else()
    gesture_add_test(batch ${name} LIBS gesture_core nlohmann_json::nlohmann_json)
  endif()
  target_compile_definitions(test_batch_${name} PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
  add_dependencies(test_batch_${name} gesture)
endforeach()
# A real single-node Slurm cluster running docs/slurm/render-array.sbatch (needs root and Debian's slurm-wlm +
# munge; skipped without them). Label `slurm`: left out of setup.sh's default test run.
add_test(NAME batch.slurm_array
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh" "$<TARGET_FILE:gesture>" "${GESTURE_SOURCE_ROOT}")
set_tests_properties(batch.slurm_array PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900)
