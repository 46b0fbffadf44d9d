# libFuzzer targets, one per reader of user input (docs/reliability.md "Fuzz targets"). Two builds use them:
#
# - A GESTURE_FUZZ=ON build (clang; the top-level CMakeLists.txt then compiles every object with
#   -fsanitize=fuzzer-no-link,address,undefined) makes each a libFuzzer program fuzz_<name>:
#     cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DGESTURE_FUZZ=ON
#     cmake --build build-fuzz --target fuzz_all && ctest --test-dir build-fuzz -L fuzz
#   Each target gets a seed folder build-fuzz/tests/fuzz/seeds/<name>/ copied from the repository's real fixtures
#   (and, for the binary formats, written by make_seeds from real data), and a ctest (label fuzz) that fuzzes it
#   for GESTURE_FUZZ_TEST_SECONDS on those seeds. Long runs: tests/fuzz/run_fuzzers.sh.
# - The normal build (tests on, any compiler) makes each a replay program fuzz_replay_<name> (replay_main.cc) and
#   a ctest fuzz_replay.<name> (label replay, in the default run) that runs the target once on every file of
#   the committed corpus tests/fuzz/corpus/<name>/, of tests/fuzz/seeds/<name>/ (the found_* crash inputs among
#   them) and on the fixture seeds: it fails when a reader lets anything but gesture::Error escape, or crashes.
set(_root "${PROJECT_SOURCE_DIR}")
set(_src "${CMAKE_CURRENT_SOURCE_DIR}")

if(GESTURE_FUZZ)
  set(GESTURE_FUZZ_TEST_SECONDS 10 CACHE STRING "Seconds each fuzz ctest fuzzes its target")
  set(_seeds "${CMAKE_CURRENT_BINARY_DIR}/seeds")
  add_executable(fuzz_make_seeds make_seeds.cc)
  target_link_libraries(fuzz_make_seeds PRIVATE gesture_tensor gesture_text gesture_core)
  add_custom_command(OUTPUT "${_seeds}/.binary_seeds"
    COMMAND fuzz_make_seeds "${_seeds}"
    COMMAND ${CMAKE_COMMAND} -E touch "${_seeds}/.binary_seeds"
    DEPENDS fuzz_make_seeds
    COMMENT "Writing the binary fuzz seeds")
  add_custom_target(fuzz_seeds DEPENDS "${_seeds}/.binary_seeds")
  add_custom_target(fuzz_all DEPENDS fuzz_seeds)
else()
  add_custom_target(fuzz_replay_all)
  add_library(fuzz_replay_main OBJECT replay_main.cc)
endif()

# gesture_add_fuzzer(<name> LIBS ... SEEDS <globs relative to the repository root>)
function(gesture_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS;SEEDS" ${ARGN})
  set(seed_files "")
  foreach(pattern IN LISTS ARG_SEEDS)
    file(GLOB files "${_root}/${pattern}")
    list(APPEND seed_files ${files})
  endforeach()
  if(NOT GESTURE_FUZZ)
    set(target fuzz_replay_${name})
    add_executable(${target} ${name}_fuzz.cc $<TARGET_OBJECTS:fuzz_replay_main>)
    target_link_libraries(${target} PRIVATE ${ARG_LIBS} gesture_core)
    target_include_directories(${target} PRIVATE "${_src}")
    add_dependencies(fuzz_replay_all ${target})
    set(folders "")
    foreach(dir "${_src}/corpus/${name}" "${_src}/seeds/${name}")
      if(EXISTS "${dir}")
        list(APPEND folders "${dir}")
      endif()
    endforeach()
    add_test(NAME fuzz_replay.${name} COMMAND ${target} ${folders} ${seed_files})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS replay TIMEOUT 120)
    return()
  endif()
  set(target fuzz_${name})
  add_executable(${target} ${name}_fuzz.cc)
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} gesture_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_all ${target})
  file(MAKE_DIRECTORY "${_seeds}/${name}")
  foreach(f IN LISTS seed_files)  # named <folder>_<file>: models/*/config.json must not overwrite each other
    get_filename_component(dir "${f}" DIRECTORY)
    get_filename_component(dir "${dir}" NAME)
    get_filename_component(base "${f}" NAME)
    configure_file("${f}" "${_seeds}/${name}/${dir}_${base}" COPYONLY)
  endforeach()
  # Fuzzes briefly on the seeds. New inputs go to a scratch folder, so the seeds stay as copied.
  add_test(NAME fuzz.${name}
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzers.sh" --build "${PROJECT_BINARY_DIR}"
      --seconds ${GESTURE_FUZZ_TEST_SECONDS} --corpus "${CMAKE_CURRENT_BINARY_DIR}/ctest-corpus" ${name})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

gesture_add_fuzzer(textgrid LIBS gesture_speech
  SEEDS tests/data/speech/*.TextGrid tests/data/beat2/*.TextGrid renders/regression/*.TextGrid tests/fuzz/seeds/textgrid/*)
gesture_add_fuzzer(timings_json LIBS gesture_speech
  SEEDS tests/data/speech/*.json tests/fuzz/seeds/timings_json/*)
gesture_add_fuzzer(clip LIBS gesture_animation
  SEEDS animations/*_*.json tests/fuzz/seeds/clip/*)
gesture_add_fuzzer(library LIBS gesture_animation
  SEEDS animations/library.json)
gesture_add_fuzzer(sem LIBS gesture_train_data
  SEEDS tests/data/train/*_sem.txt tests/fuzz/seeds/sem/*)
gesture_add_fuzzer(safetensors LIBS gesture_tensor
  SEEDS models/predictor/model.safetensors)
gesture_add_fuzzer(model_config LIBS gesture_predictor
  SEEDS models/predictor/config.json models/untrained-tiny/config.json)
gesture_add_fuzzer(vector_cache LIBS gesture_text
  SEEDS tests/fuzz/seeds/vector_cache/*)
gesture_add_fuzzer(markup LIBS gesture_text
  SEEDS tests/fuzz/seeds/markup/*)
gesture_add_fuzzer(wav LIBS gesture_speech
  SEEDS tests/fuzz/seeds/wav/*)
gesture_add_fuzzer(timing_report LIBS gesture_golden gesture_report
  SEEDS renders/regression/*/timing.json)
gesture_add_fuzzer(timeline LIBS gesture_report
  SEEDS tests/data/schedule/timeline.json tests/fuzz/seeds/timeline/*)
gesture_add_fuzzer(review LIBS gesture_review
  SEEDS tests/data/schedule/timeline.json renders/regression/beats_anger/timing.json tests/fuzz/seeds/review/*)
gesture_add_fuzzer(beat_style LIBS gesture_animation
  SEEDS tests/fuzz/seeds/beat_style/*)
gesture_add_fuzzer(sentence_cache LIBS gesture_text
  SEEDS tests/fuzz/seeds/sentence_cache/*)
gesture_add_fuzzer(urdf LIBS gesture_interchange gesture_animation
  SEEDS robots/haru/haru.urdf tests/data/animation/robot.urdf tests/fuzz/seeds/urdf/*)
gesture_add_fuzzer(bvh LIBS gesture_interchange gesture_animation
  SEEDS tests/fuzz/seeds/bvh/*)
if(GESTURE_WITH_GL)
  gesture_add_fuzzer(pose LIBS gesture_sim
    SEEDS tests/fuzz/seeds/pose/*)
  gesture_add_fuzzer(manifest LIBS gesture_batch_data
    SEEDS tests/fuzz/seeds/manifest/*)
  gesture_add_fuzzer(batch_report LIBS gesture_batch_data
    SEEDS tests/fuzz/seeds/batch_report/*)
  gesture_add_fuzzer(regress_suite LIBS gesture_regress
    SEEDS renders/regression/suite.json)
  if(TARGET gesture_studio)
    gesture_add_fuzzer(render_request LIBS gesture_studio
      SEEDS tests/fuzz/seeds/render_request/*)
    gesture_add_fuzzer(clip_edit LIBS gesture_studio
      SEEDS tests/fuzz/seeds/clip_edit/*)
  endif()
endif()
