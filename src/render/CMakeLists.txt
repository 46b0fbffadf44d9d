find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
add_library(gesture_render STATIC image.cc renderer.cc video_writer.cc playback.cc)
# Exactly one GL platform library: MuJoCo finds OSMesaGetProcAddress in the process (libEGL would win and fail).
target_link_libraries(gesture_render PUBLIC gesture_sim gesture_core
                      PRIVATE mujoco::mujoco PkgConfig::OSMESA PkgConfig::STB nlohmann_json::nlohmann_json)
