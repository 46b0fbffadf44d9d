# End-to-end tests of the gesture executable (the real CLI on the shipped robot, library and baseline).
gesture_add_test(cli render LIBS gesture_render gesture_core nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_render PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_cli_render gesture)
gesture_add_test(cli commands LIBS gesture_core nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_commands PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_cli_commands gesture)
# review.html in headless Chromium (Debian's chromium package): label `browser`.
gesture_add_test(cli review_page LIBS gesture_image gesture_core nlohmann_json::nlohmann_json LABELS browser)
target_compile_definitions(test_cli_review_page PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_cli_review_page gesture)
# gesture check on timing.json files (exit codes, error ids).
gesture_add_test(cli check LIBS gesture_core nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_check PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_cli_check gesture)
# gesture regress and check --golden on an edited copy of the library: label `regression`.
gesture_add_test(cli regress LIBS gesture_core nlohmann_json::nlohmann_json LABELS regression)
target_compile_definitions(test_cli_regress PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_cli_regress gesture)
gesture_add_test(cli interrupt LIBS gesture_core)
target_compile_definitions(test_cli_interrupt PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_cli_interrupt gesture)
# Gesture marks in the text (docs/markup.md) through speak, predict and render.
gesture_add_test(cli markup LIBS gesture_core nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_markup PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_cli_markup gesture)
# The checked parser of numeric flags (src/cli/number_option.cc, compiled in) and the issue-10 flag cases.
gesture_add_test(cli number_option LIBS gesture_core CLI11::CLI11)
target_sources(test_cli_number_option PRIVATE "${PROJECT_SOURCE_DIR}/src/cli/number_option.cc")
target_include_directories(test_cli_number_option PRIVATE "${PROJECT_SOURCE_DIR}/src")
target_compile_definitions(test_cli_number_option PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_cli_number_option gesture)
# The figures in docs/ are what the build makes today (docs/make_figures.sh --check; ~30 s): label `figures`.
add_test(NAME docs_figures_current
         COMMAND bash "${PROJECT_SOURCE_DIR}/docs/make_figures.sh" --check --gesture "$<TARGET_FILE:gesture>")
gesture_scaled_timeout(_docs_figures_timeout 300)
set_tests_properties(docs_figures_current PROPERTIES LABELS figures TIMEOUT ${_docs_figures_timeout})
# Module fields -> flags in the CLI's error messages (src/cli/flag_wording.cc, compiled in).
gesture_add_test(cli flag_wording LIBS gesture_core)
target_sources(test_cli_flag_wording PRIVATE "${PROJECT_SOURCE_DIR}/src/cli/flag_wording.cc")
target_include_directories(test_cli_flag_wording PRIVATE "${PROJECT_SOURCE_DIR}/src")
# Imported timings (TextGrid, JSON) refused through speak and render (issue 25).
gesture_add_test(cli timings_input LIBS gesture_core)
target_compile_definitions(test_cli_timings_input PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_cli_timings_input gesture)
# Usage errors of every class over the real executable (src/cli/usage_error.cc), and unwritable standard output.
gesture_add_test(cli usage_error LIBS gesture_core CLI11::CLI11)
target_include_directories(test_cli_usage_error PRIVATE "${PROJECT_SOURCE_DIR}/src")
target_compile_definitions(test_cli_usage_error PRIVATE GESTURE_BINARY="$<TARGET_FILE:gesture>")
add_dependencies(test_cli_usage_error gesture)
