# The Python extension module `gesture` (docs/python.md): pybind11 bindings over the modules, one bind_<area>.cc
# each (bind_gl_<area>.cc for those that need MuJoCo/OSMesa, built only with GESTURE_WITH_GL), written to
# build/python/ beside its type stub gesture.pyi. Built only where the top-level CMakeLists.txt found Python's
# headers and pybind11 (GESTURE_PYTHON_MODULE).
set(GESTURE_PYTHON_GL_SOURCES)
if(GESTURE_WITH_GL)
  set(GESTURE_PYTHON_GL_SOURCES bind_gl_render.cc)
endif()
add_library(gesture_python MODULE module.cc bind_check.cc bind_library.cc bind_predict.cc bind_speech.cc
            python_util.cc ${GESTURE_PYTHON_GL_SOURCES})
target_include_directories(gesture_python PRIVATE "${PROJECT_SOURCE_DIR}/src")
# gesture.__version__ is `gesture --version`: the CMake project version.
target_compile_definitions(gesture_python PRIVATE GESTURE_VERSION="${PROJECT_VERSION}")
if(GESTURE_WITH_GL)
  target_compile_definitions(gesture_python PRIVATE GESTURE_HAVE_RENDER)
endif()
# PUBLIC: what python_util.h includes (the layering check reads a header's includes as its target's interface).
target_link_libraries(gesture_python PUBLIC gesture_core nlohmann_json::nlohmann_json)
target_link_libraries(gesture_python PRIVATE pybind11::module gesture_report gesture_golden gesture_text
                      gesture_predictor gesture_speech gesture_animation gesture_schedule)
# The render bindings only where the GL modules were built.
foreach(library interchange render pipeline)
  target_link_libraries(gesture_python PRIVATE $<TARGET_NAME_IF_EXISTS:gesture_${library}>)
endforeach()
# Named gesture.<python's extension suffix>; only the module's init function is exported, and the static
# libraries' symbols stay inside it (another extension in the same interpreter cannot clash with them).
pybind11_extension(gesture_python)
set_target_properties(gesture_python PROPERTIES OUTPUT_NAME gesture LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python"
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_options(gesture_python PRIVATE -Wl,--exclude-libs,ALL)
# The stub beside the module, so editors and type checkers find it with PYTHONPATH=build/python.
add_custom_command(TARGET gesture_python POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different "${CMAKE_CURRENT_SOURCE_DIR}/gesture.pyi"
                           "${CMAKE_BINARY_DIR}/python/gesture.pyi")
