gesture_add_test(layering layering LIBS gesture_layering)
# The command the failure message names for a stale module table.
target_compile_definitions(test_layering_layering PRIVATE
  GESTURE_LAYERING_WRITE_COMMAND="cmake --build ${CMAKE_BINARY_DIR} --target module_table")
