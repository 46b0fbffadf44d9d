gesture_add_test(image image LIBS gesture_image)
gesture_add_test(image draw LIBS gesture_image)
