# The bench machinery (tables, JSON layout, a tiny configuration end to end). No timed assertion: the benchmark
# itself is `gesture bench`, never part of the test run.
gesture_add_test(bench bench LIBS gesture_bench)
