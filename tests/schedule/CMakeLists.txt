gesture_add_test(schedule timeline LIBS gesture_schedule)
gesture_add_test(schedule export LIBS gesture_schedule)
gesture_add_test(schedule overrides LIBS gesture_schedule)
gesture_add_test(schedule beat_velocity LIBS gesture_schedule)
