gesture_add_test(pipeline staging LIBS gesture_pipeline)
gesture_add_test(pipeline render_job LIBS gesture_pipeline)
