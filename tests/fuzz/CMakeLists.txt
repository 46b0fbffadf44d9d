# libFuzzer targets, one per input parser (docs/reliability.md). Built only with -DGESTURE_FUZZ=ON and clang; the
# top-level CMakeLists.txt then compiles every object with -fsanitize=fuzzer-no-link,address,undefined.
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DGESTURE_FUZZ=ON
#   cmake --build build-fuzz --target fuzz_all && ctest --test-dir build-fuzz -L fuzz
# Each target gets a seed folder build-fuzz/tests/fuzz/seeds/<name>/ copied from the repository's real fixtures
# (and, for the binary formats, written by make_seeds from real data; tests/fuzz/seeds/<name>/found_* are the
# inputs of the crashes fuzzing found, kept so that every run replays them), and a ctest (label fuzz) that fuzzes it for
# GESTURE_FUZZ_TEST_SECONDS on those seeds. Long runs: tests/fuzz/run_fuzzers.sh.
set(GESTURE_FUZZ_TEST_SECONDS 10 CACHE STRING "Seconds each fuzz ctest fuzzes its target")
set(_seeds "${CMAKE_CURRENT_BINARY_DIR}/seeds")
set(_root "${PROJECT_SOURCE_DIR}")

add_executable(fuzz_make_seeds make_seeds.cc)
target_link_libraries(fuzz_make_seeds PRIVATE gesture_tensor gesture_text gesture_core)
add_custom_command(OUTPUT "${_seeds}/.binary_seeds"
  COMMAND fuzz_make_seeds "${_seeds}"
  COMMAND ${CMAKE_COMMAND} -E touch "${_seeds}/.binary_seeds"
  DEPENDS fuzz_make_seeds
  COMMENT "Writing the binary fuzz seeds")
add_custom_target(fuzz_seeds DEPENDS "${_seeds}/.binary_seeds")
add_custom_target(fuzz_all DEPENDS fuzz_seeds)

# gesture_add_fuzzer(<name> LIBS ... SEEDS <globs relative to the repository root>)
function(gesture_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS;SEEDS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${name}_fuzz.cc)
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} gesture_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_all ${target})
  file(MAKE_DIRECTORY "${_seeds}/${name}")
  foreach(pattern IN LISTS ARG_SEEDS)
    file(GLOB files "${_root}/${pattern}")
    foreach(f IN LISTS files)  # named <folder>_<file>: models/*/config.json must not overwrite each other
      get_filename_component(dir "${f}" DIRECTORY)
      get_filename_component(dir "${dir}" NAME)
      get_filename_component(base "${f}" NAME)
      configure_file("${f}" "${_seeds}/${name}/${dir}_${base}" COPYONLY)
    endforeach()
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
if(GESTURE_WITH_GL)
  gesture_add_fuzzer(pose LIBS gesture_sim
    SEEDS tests/fuzz/seeds/pose/*)
endif()
