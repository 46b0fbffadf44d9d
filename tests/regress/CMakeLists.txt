gesture_add_test(regress suite LIBS gesture_regress gesture_golden nlohmann_json::nlohmann_json)
# Renders: the shipped suite against its goldens, and a small suite's update/compare cycle (about 40 s).
gesture_add_test(regress regress LIBS gesture_regress gesture_golden gesture_image LABELS regression)
