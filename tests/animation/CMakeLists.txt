gesture_add_test(animation clip LIBS gesture_animation)
gesture_add_test(animation robot_limits LIBS gesture_animation)
gesture_add_test(animation validate LIBS gesture_animation)
gesture_add_test(animation library LIBS gesture_animation)
gesture_add_test(animation kinematics LIBS gesture_animation)
gesture_add_test(animation urdf_tree LIBS gesture_animation)
# Runs the library generator and compares its output with the committed animations/ (src/animation/make_animations.cc).
gesture_add_test(animation make_animations LIBS gesture_core)
target_compile_definitions(test_animation_make_animations PRIVATE
  GESTURE_MAKE_ANIMATIONS="$<TARGET_FILE:gesture_make_animations>")
add_dependencies(test_animation_make_animations gesture_make_animations)
gesture_add_test(animation lint LIBS gesture_animation)

# The shipped JSON Schemas checked by a real validator, when python3-jsonschema is installed (optional).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import jsonschema" RESULT_VARIABLE _jsonschema_missing
                  OUTPUT_QUIET ERROR_QUIET)
  if(_jsonschema_missing EQUAL 0)
    add_test(NAME animation.schema_jsonschema
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/schema_check.py ${GESTURE_SOURCE_ROOT})
    set_tests_properties(animation.schema_jsonschema PROPERTIES LABELS animation)
  endif()
endif()
gesture_add_test(animation beat_style LIBS gesture_animation)
