gesture_add_test(render renderer LIBS gesture_render)
gesture_add_test(render video_writer LIBS gesture_render)
gesture_add_test(render frame_queue LIBS gesture_render)
gesture_add_test(render playback LIBS gesture_render)
