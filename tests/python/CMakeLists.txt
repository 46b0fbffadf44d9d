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
set_tests_properties(python_pytest PROPERTIES LABELS python TIMEOUT 600
                     ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GESTURE_CLI=$<TARGET_FILE:gesture>;PYTHONDONTWRITEBYTECODE=1")
