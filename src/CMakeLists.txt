# Each module folder adds its own library target gesture_<module> (cli: the gesture executable).
#
# GESTURE_MODULES is the layer order, lowest first, and the single source of truth for it: a module may link and
# include only modules before it. tests/layering (ctest -L layering) checks every target_link_libraries and every
# #include under src/ against it, and generates docs/architecture.md's module table from the same data
# (cmake --build build --target module_table). Modules are added in this order.
set(GESTURE_MODULES
  core report image review golden text tensor gemm bert predictor speech animation schedule interchange sync_metrics beats train
  bench
  sim render check pipeline regress mapping batch studio
  cli python)
# The modules that need MuJoCo/OSMesa, built only with GESTURE_WITH_GL; no other module may depend on one of them.
set(GESTURE_GL_MODULES sim render check pipeline regress mapping batch studio)

foreach(module IN LISTS GESTURE_MODULES)
  if(module IN_LIST GESTURE_GL_MODULES AND NOT GESTURE_WITH_GL)
    continue()
  endif()
  # The Python module only where its build tools were found (CMakeLists.txt, GESTURE_PYTHON_MODULE).
  if(module STREQUAL "python" AND NOT GESTURE_PYTHON_MODULE)
    continue()
  endif()
  if(NOT module IN_LIST GESTURE_SKIP_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()
