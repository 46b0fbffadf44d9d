# gesture_sim: MuJoCo model/state, pose sequences, the files a scene reads (scene_files.cc), and gesture lint's
# scene check (scene_lint.cc), which compares each scene with its URDF through gesture_animation (GL-free: the
# arrow points down).
add_library(gesture_sim STATIC mujoco_error.cc sim.cc pose_sequence.cc scene_files.cc scene_lint.cc)
target_link_libraries(gesture_sim PUBLIC gesture_animation gesture_core PRIVATE mujoco::mujoco nlohmann_json::nlohmann_json)
