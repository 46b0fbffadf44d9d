# gesture studio: its parts alone (events, file watching, paths, requests, the queue, clip edits), the server over
# real HTTP on 127.0.0.1, and the page in Debian's headless Chromium (label browser).
gesture_add_test(studio event_hub LIBS gesture_studio)
gesture_add_test(studio file_watch LIBS gesture_studio)
gesture_add_test(studio path_policy LIBS gesture_studio)
gesture_add_test(studio render_request LIBS gesture_studio)
gesture_add_test(studio render_queue LIBS gesture_studio)
gesture_add_test(studio clip_editor LIBS gesture_studio)
gesture_add_test(studio studio_server LIBS gesture_studio PkgConfig::CPP_HTTPLIB)
