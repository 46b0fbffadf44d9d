# Each module folder adds its own library target gesture_<module>.
# Modules are added in dependency order; a module folder that does not exist yet is skipped.
set(GESTURE_GL_FREE_MODULES core report image review golden text tensor gemm bert predictor speech animation schedule interchange sync_metrics bench)
set(GESTURE_GL_MODULES sim render check pipeline regress mapping batch)

foreach(module IN LISTS GESTURE_GL_FREE_MODULES)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt" AND NOT module IN_LIST GESTURE_SKIP_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()

if(GESTURE_WITH_GL)
  foreach(module IN LISTS GESTURE_GL_MODULES)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt" AND NOT module IN_LIST GESTURE_SKIP_MODULES)
      add_subdirectory(${module})
    endif()
  endforeach()
endif()

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/train/CMakeLists.txt" AND NOT "train" IN_LIST GESTURE_SKIP_MODULES)
  add_subdirectory(train)
endif()

add_subdirectory(cli)
