add_library(gesture_core STATIC error.cc emotion.cc fd_io.cc file_stamp.cc file_util.cc format.cc interrupt.cc json_reader.cc json_util.cc paths.cc subprocess.cc utf8.cc)
target_include_directories(gesture_core PUBLIC "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(gesture_core PUBLIC nlohmann_json::nlohmann_json)
target_compile_definitions(gesture_core PRIVATE GESTURE_DATA_ROOT="${GESTURE_DATA_ROOT}")
