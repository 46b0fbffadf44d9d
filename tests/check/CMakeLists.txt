gesture_add_test(check stroke LIBS gesture_check)
gesture_add_test(check measure LIBS gesture_check)
gesture_add_test(check calibrate LIBS gesture_check gesture_animation)
gesture_add_test(check stroke_meter LIBS gesture_check)
