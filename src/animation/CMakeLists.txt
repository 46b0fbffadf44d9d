# gesture_animation: clip format, library index, validation against the robot's URDF limits (urdfdom), sampling.
# No MuJoCo/OSMesa here. Debian's liburdfdom-dev ships pkg-config files (urdfdom, urdfdom_headers) but no CMake
# config for urdfdom itself, so it is found with pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

add_library(gesture_animation STATIC beat_style.cc clip.cc kinematics.cc robot_limits.cc urdf_tree.cc validate.cc library.cc lint.cc)
target_link_libraries(gesture_animation PUBLIC gesture_core nlohmann_json::nlohmann_json PRIVATE PkgConfig::URDFDOM)

# Writes the shipped library (animations/*.json) from code; run by hand after changing a clip design:
#   build/src/animation/gesture_make_animations animations robots/haru/haru.urdf
add_executable(gesture_make_animations make_animations.cc)
target_link_libraries(gesture_make_animations PRIVATE gesture_animation gesture_core)
