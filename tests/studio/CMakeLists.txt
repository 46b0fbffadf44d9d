# gesture studio: its parts alone (events, file watching, paths, requests, the queue, clip edits), the server over
# real HTTP on 127.0.0.1, and the page in Debian's headless Chromium (label browser).
gesture_add_test(studio event_hub LIBS gesture_studio)
gesture_add_test(studio file_watch LIBS gesture_studio)
gesture_add_test(studio path_policy LIBS gesture_studio)
gesture_add_test(studio render_request LIBS gesture_studio)
gesture_add_test(studio render_queue LIBS gesture_studio)
gesture_add_test(studio clip_editor LIBS gesture_studio)
gesture_add_test(studio studio_server LIBS gesture_studio PkgConfig::CPP_HTTPLIB)
# The page in headless Chromium through Playwright (label browser, ~20 s; needs chromium and playwright-core, both
# installed by setup.sh).
add_test(NAME studio.browser
         COMMAND node "${CMAKE_CURRENT_SOURCE_DIR}/studio_browser_test.cjs" "$<TARGET_FILE:gesture>" "${GESTURE_SOURCE_ROOT}")
gesture_scaled_timeout(_studio_browser_timeout 180)
set_tests_properties(studio.browser PROPERTIES LABELS browser TIMEOUT ${_studio_browser_timeout}
                     ENVIRONMENT "NODE_PATH=${GESTURE_SOURCE_ROOT}/models/cache/npm-playwright/node_modules;\
GESTURE_TEST_TIME_SCALE=${GESTURE_TEST_TIME_SCALE}")
