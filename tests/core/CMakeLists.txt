gesture_add_test(core error LIBS gesture_core)
gesture_add_test(core emotion LIBS gesture_core)
gesture_add_test(core file_util LIBS gesture_core)
gesture_add_test(core paths LIBS gesture_core)
