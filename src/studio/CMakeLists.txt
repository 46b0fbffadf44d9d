# gesture studio: the local web app for prototyping mappings (docs/studio.md). HTTP with Debian's cpp-httplib;
# the page (web/) is compiled into the binary, so the studio serves nothing from disk but its renders.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB IMPORTED_TARGET GLOBAL cpp-httplib)  # GLOBAL: the tests' client uses it too
if(NOT CPP_HTTPLIB_FOUND)
  message(FATAL_ERROR "gesture studio needs cpp-httplib: apt-get install libcpp-httplib-dev (./setup.sh does), "
                      "or configure with -DGESTURE_SKIP_MODULES=studio")
endif()

set(STUDIO_WEB_ASSETS "${CMAKE_CURRENT_BINARY_DIR}/generated/studio/web_assets.h")
add_custom_command(
  OUTPUT "${STUDIO_WEB_ASSETS}"
  COMMAND "${CMAKE_COMMAND}" "-DOUT=${STUDIO_WEB_ASSETS}" "-DHTML=${CMAKE_CURRENT_SOURCE_DIR}/web/studio.html"
          "-DJS=${CMAKE_CURRENT_SOURCE_DIR}/web/studio.js" -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake"
  DEPENDS web/studio.html web/studio.js embed_web_assets.cmake
  COMMENT "Embedding the studio page")

add_library(gesture_studio STATIC event_hub.cc file_watch.cc path_policy.cc render_request.cc render_queue.cc
            job_runner.cc clip_editor.cc studio_http.cc studio_server.cc "${STUDIO_WEB_ASSETS}")
target_include_directories(gesture_studio PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
# PkgConfig::CPP_HTTPLIB brings the defines Debian's libcpp-httplib.so was built with (its classes' layout
# depends on them).
target_link_libraries(gesture_studio PUBLIC gesture_pipeline gesture_mapping gesture_render gesture_animation gesture_report gesture_core
                      nlohmann_json::nlohmann_json PRIVATE PkgConfig::CPP_HTTPLIB)
