# Speech: espeak-ng synthesis with word timings, WAV files, imported timings (TextGrid, JSON).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)

# The espeak-ng helper program each synthesis starts (espeak_child_main.cc); only it links espeak-ng.
add_executable(gesture_espeak_child espeak_child_main.cc)
set_target_properties(gesture_espeak_child PROPERTIES OUTPUT_NAME gesture-espeak-child)
target_link_libraries(gesture_espeak_child PRIVATE gesture_core PkgConfig::ESPEAK_NG)

# Where the programs find the helper: this build tree's, unless an install names its own (./setup.sh image:
# PREFIX/libexec/gesture/gesture-espeak-child). $GESTURE_ESPEAK_CHILD overrides both at run time.
set(GESTURE_ESPEAK_CHILD_PATH "" CACHE FILEPATH "The espeak-ng helper the programs start (empty: the one this build makes)")
if(GESTURE_ESPEAK_CHILD_PATH)
  set(_gesture_espeak_child "${GESTURE_ESPEAK_CHILD_PATH}")
else()
  set(_gesture_espeak_child "$<TARGET_FILE:gesture_espeak_child>")
endif()

add_library(gesture_speech STATIC
  espeak_synthesizer.cc
  limits.cc
  mfa_json.cc
  stress_alignment.cc
  textgrid.cc
  timings.cc
  timings_json.cc
  wav.cc
  word_alignment.cc)
target_link_libraries(gesture_speech
  PUBLIC gesture_text gesture_core
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(gesture_speech PRIVATE GESTURE_ESPEAK_CHILD_PATH="${_gesture_espeak_child}")
# Whatever links the speech library can synthesize: the helper is built with it.
add_dependencies(gesture_speech gesture_espeak_child)
