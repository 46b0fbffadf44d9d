gesture_add_test(golden check LIBS gesture_golden)
gesture_add_test(golden timing_compare LIBS gesture_golden)
gesture_add_test(golden frame_compare LIBS gesture_golden gesture_image)
