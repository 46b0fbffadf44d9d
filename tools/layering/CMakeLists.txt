# The layering check (tests/layering, ctest -L layering) and the generator of docs/architecture.md's module table.
# GL-free, standard library only; it reads the source tree, so it is outside the layering it checks.
add_library(gesture_layering STATIC layering.cc)
target_include_directories(gesture_layering PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")

# Regenerate the module table: cmake --build build --target module_table
add_executable(gesture_layering_tool main.cc)
set_target_properties(gesture_layering_tool PROPERTIES OUTPUT_NAME gesture_layering)
target_link_libraries(gesture_layering_tool PRIVATE gesture_layering gesture_core)
target_compile_definitions(gesture_layering_tool PRIVATE GESTURE_SOURCE_ROOT="${GESTURE_SOURCE_ROOT}")
add_custom_target(module_table COMMAND gesture_layering_tool --write VERBATIM)
