# Tests mirror sources: tests/<module>/<file>_test.cc. gesture_add_test(<module> <name> LIBS ...) builds one
# GoogleTest executable and registers its cases with ctest (labels: the module name).
include(GoogleTest)

function(gesture_add_test module name)
  cmake_parse_arguments(ARG "" "" "LIBS;LABELS" ${ARGN})
  set(target test_${module}_${name})
  add_executable(${target} ${name}_test.cc)
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    GESTURE_SOURCE_ROOT="${GESTURE_SOURCE_ROOT}"
    GESTURE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data")
  gtest_discover_tests(${target} PROPERTIES LABELS "${module};${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

foreach(module core text predictor speech animation schedule train)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt" AND NOT module IN_LIST GESTURE_SKIP_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()
if(GESTURE_WITH_GL)
  foreach(module sim render check assets cli)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt" AND NOT module IN_LIST GESTURE_SKIP_MODULES)
      add_subdirectory(${module})
    endif()
  endforeach()
endif()
