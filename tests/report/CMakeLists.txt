gesture_add_test(report bands LIBS gesture_report)
gesture_add_test(report timing_report LIBS gesture_report)
gesture_add_test(report timeline_file LIBS gesture_report)
