gesture_add_test(sim sim LIBS gesture_sim mujoco::mujoco)
gesture_add_test(sim pose_sequence LIBS gesture_sim)
gesture_add_test(sim scene_lint LIBS gesture_sim)
gesture_add_test(sim scene_files LIBS gesture_sim)
