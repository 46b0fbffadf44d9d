gesture_add_test(review review_data LIBS gesture_review)
gesture_add_test(review review_html LIBS gesture_review)
gesture_add_test(review timeline_image LIBS gesture_review)
gesture_add_test(review timeline_layout LIBS gesture_review)
