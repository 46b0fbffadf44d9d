# Batch runs: manifest parsing, sharding, reports and merging (GL-free), and `gesture batch` end to end.
gesture_add_test(batch manifest LIBS gesture_batch_data)
gesture_add_test(batch shard LIBS gesture_batch_data)
gesture_add_test(batch report LIBS gesture_batch_data)
gesture_add_test(batch run_batch LIBS gesture_batch gesture_batch_data gesture_core nlohmann_json::nlohmann_json)
target_compile_definitions(test_batch_run_batch PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_batch_run_batch gesture)
# A real single-node Slurm cluster running docs/slurm/render-array.sbatch (needs root and Debian's slurm-wlm +
# munge; skipped without them). Label `slurm`: left out of setup.sh's default test run.
add_test(NAME batch.slurm_array
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh" "$<TARGET_FILE:gesture>" "${GESTURE_SOURCE_ROOT}")
set_tests_properties(batch.slurm_array PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900)
