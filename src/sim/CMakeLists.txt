add_library(gesture_sim STATIC mujoco_error.cc sim.cc pose_sequence.cc)
target_link_libraries(gesture_sim PUBLIC gesture_core PRIVATE mujoco::mujoco nlohmann_json::nlohmann_json)
