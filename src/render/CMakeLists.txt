find_package(Threads REQUIRED)
add_library(gesture_render STATIC renderer.cc video_writer.cc frame_queue.cc playback.cc)
# Exactly one GL platform library: MuJoCo finds OSMesaGetProcAddress in the process (libEGL would win and fail).
target_link_libraries(gesture_render PUBLIC gesture_image gesture_sim gesture_core Threads::Threads
                      PRIVATE mujoco::mujoco PkgConfig::OSMESA nlohmann_json::nlohmann_json)
