# Speech: espeak-ng synthesis with word timings, WAV files, imported timings (TextGrid, JSON).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)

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
  PRIVATE PkgConfig::ESPEAK_NG nlohmann_json::nlohmann_json)
