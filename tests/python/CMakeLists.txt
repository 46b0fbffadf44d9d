# The Python module's pytest suite (docs/python.md): every function, its errors and numpy shapes, the stub, and
# render against the CLI. One ctest test, label python, in the default run: pytest on this folder with the module
# on PYTHONPATH and the gesture executable named by GESTURE_CLI.
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import numpy, pytest" RESULT_VARIABLE _gesture_pytest_missing
                OUTPUT_QUIET ERROR_QUIET)
if(_gesture_pytest_missing)
  message(STATUS "Python tests: not registered (${Python3_EXECUTABLE} lacks numpy or pytest: python3-numpy, "
                 "python3-pytest; ./setup.sh installs them)")
  return()
endif()
add_test(NAME python_pytest
         COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}"
         WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
set(_gesture_pytest_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GESTURE_CLI=$<TARGET_FILE:gesture>;PYTHONDONTWRITEBYTECODE=1")
if(GESTURE_SANITIZE)
  # The sanitized module in Debian's unsanitized python3: the interpreter starts with the ASan runtime preloaded
  # (the one shared runtime every program of this build links, top-level CMakeLists.txt), inherited by the python3
  # and gesture processes the tests start. LeakSanitizer is off in these processes: CPython keeps its interned
  # objects and module state until exit by design, thousands of reports that are not ours; the module's code is
  # leak-checked by the C++ tests of the same libraries. ASan and UBSan stay on. The rest as setup.sh's
  # sanitizer_env.
  list(APPEND _gesture_pytest_env "LD_PRELOAD=${GESTURE_ASAN_RUNTIME}"
       "ASAN_OPTIONS=detect_leaks=0:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1")
endif()
gesture_scaled_timeout(_gesture_pytest_timeout 600)
set_tests_properties(python_pytest PROPERTIES LABELS python TIMEOUT ${_gesture_pytest_timeout}
                     ENVIRONMENT "${_gesture_pytest_env}")
