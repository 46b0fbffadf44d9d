# The gesture executable: main.cc plus one cmd_<name>.cc per subcommand (cmd_gl_<name>.cc for those that need
# MuJoCo/OSMesa) and the helpers they share (numeric flags, the dataset flags, module fields -> flags in errors,
# output folders, render flags). Subcommands register themselves (see command.h); this file links every module
# that was built.
file(GLOB GESTURE_CLI_COMMANDS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc")
file(GLOB GESTURE_CLI_GL_COMMANDS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmd_gl_*.cc")
if(NOT GESTURE_WITH_GL)
  list(REMOVE_ITEM GESTURE_CLI_COMMANDS ${GESTURE_CLI_GL_COMMANDS})
endif()

set(GESTURE_CLI_SUPPORT)
if(GESTURE_WITH_GL)
  list(APPEND GESTURE_CLI_SUPPORT render_options.cc)
endif()
add_executable(gesture main.cc number_option.cc dataset_options.cc flag_wording.cc output_folder.cc usage_error.cc
               ${GESTURE_CLI_SUPPORT} ${GESTURE_CLI_COMMANDS})
target_include_directories(gesture PRIVATE "${PROJECT_SOURCE_DIR}/src")
# `gesture --version` prints the CMake project version.
target_compile_definitions(gesture PRIVATE GESTURE_VERSION="${PROJECT_VERSION}")
target_link_libraries(gesture PRIVATE gesture_core CLI11::CLI11)
if(GESTURE_WITH_GL)
  # GL-free subcommands add their MuJoCo parts (e.g. lint's scene check) only when sim is built.
  target_compile_definitions(gesture PRIVATE GESTURE_HAVE_SIM)
endif()
# Each library only where it was built (GL modules need GESTURE_WITH_GL; any can be in GESTURE_SKIP_MODULES).
foreach(library image report review golden text tensor gemm bert predictor speech animation schedule sync_metrics bench sim
                render check pipeline regress mapping batch_data batch studio train_data train)
  target_link_libraries(gesture PRIVATE $<TARGET_NAME_IF_EXISTS:gesture_${library}>)
endforeach()
