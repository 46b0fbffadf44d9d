# Tests mirror sources: tests/<module>/<file>_test.cc. gesture_add_test(<module> <name> LIBS ...) builds one
# GoogleTest executable and registers its cases with ctest (label: the module name, or LABELS' first entry).
include(GoogleTest)

# Wall-clock bounds of tests that wait for real work scale with GESTURE_TEST_TIME_SCALE (tests/support/time_scale.h,
# the browser and Python tests): the sanitizer build sets it for every test, measured from its slowdown
# (docs/reliability.md); the normal build leaves it unset, so its bounds stay as written.
# gesture_scaled_timeout(<var> <seconds>) gives a ctest TIMEOUT scaled the same way (a whole number).
if(GESTURE_SANITIZE)
  set(GESTURE_TEST_TIME_SCALE 4 CACHE STRING "Whole-number factor on the wall-clock bounds of tests (sanitizer build)")
  set(GESTURE_TEST_ENVIRONMENT ENVIRONMENT "GESTURE_TEST_TIME_SCALE=${GESTURE_TEST_TIME_SCALE}")
else()
  set(GESTURE_TEST_TIME_SCALE 1)
  set(GESTURE_TEST_ENVIRONMENT)
endif()
function(gesture_scaled_timeout var seconds)
  math(EXPR scaled "${seconds} * ${GESTURE_TEST_TIME_SCALE}")
  set(${var} ${scaled} PARENT_SCOPE)
endfunction()

function(gesture_add_test module name)
  cmake_parse_arguments(ARG "" "" "LIBS;LABELS" ${ARGN})
  set(target test_${module}_${name})
  add_executable(${target} ${name}_test.cc)
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_FUNCTION_LIST_DIR}")  # tests/support/
  target_compile_definitions(${target} PRIVATE
    GESTURE_SOURCE_ROOT="${GESTURE_SOURCE_ROOT}"
    GESTURE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data")
  # One label per test: gtest_discover_tests cannot carry a list of labels through to ctest, so a test given
  # LABELS (e.g. torch, slow) carries that label instead of its module's.
  if(ARG_LABELS)
    list(GET ARG_LABELS 0 label)
  else()
    set(label ${module})
  endif()
  gtest_discover_tests(${target} PROPERTIES LABELS "${label}" ${GESTURE_TEST_ENVIRONMENT} DISCOVERY_TIMEOUT 60)
endfunction()

# The layering of src/ (tests/layering): GL-free, reads the source tree.
add_subdirectory(layering)
# The container image built without a registry (tests/container; labels container and slow, not in the default run).
add_subdirectory(container)
foreach(module core report image review golden text tensor gemm bert predictor speech animation schedule interchange sync_metrics beats bench train)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt" AND NOT module IN_LIST GESTURE_SKIP_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()
if(GESTURE_WITH_GL)
  foreach(module sim render check pipeline regress mapping batch studio assets cli)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt" AND NOT module IN_LIST GESTURE_SKIP_MODULES)
      add_subdirectory(${module})
    endif()
  endforeach()
endif()
# The Python module's pytest suite (tests/python), where the module is built.
if(GESTURE_PYTHON_MODULE AND NOT "python" IN_LIST GESTURE_SKIP_MODULES)
  add_subdirectory(python)
endif()
# Every fuzz target replayed on its committed corpus (tests/fuzz, ctest -L fuzz_replay); a GESTURE_FUZZ build adds
# tests/fuzz itself, as libFuzzer programs.
if(NOT GESTURE_FUZZ)
  add_subdirectory(fuzz)
endif()
