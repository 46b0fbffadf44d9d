gesture_add_test(text words LIBS gesture_text)
