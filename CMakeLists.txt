cmake_minimum_required(VERSION 3.25)
project(gesture_testbed VERSION 0.1.0 LANGUAGES CXX)

# One module per folder under src/, one target each, dependencies one way:
#   core <- text <- predictor <- (train)
#   core <- speech, animation <- schedule (schedule also uses text)
#   core <- sim <- render <- check        (only sim/render link MuJoCo/OSMesa)
#   cli links everything that was built.
option(GESTURE_WITH_GL "Build the MuJoCo/OSMesa modules (sim, render, check)" ON)
option(GESTURE_WITH_TORCH "Build the libtorch trainer (src/train)" OFF)
option(GESTURE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GESTURE_BUILD_BENCHMARKS "Build the Google Benchmark targets" OFF)
# Modules to leave out (e.g. "speech;predictor"), for working on one part while another is mid-change.
set(GESTURE_SKIP_MODULES "" CACHE STRING "Semicolon-separated src/ modules not to build")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Designated initializers leave fields to their defaults on purpose (Location{.file = ...}).
add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)

# Sanitizers (docs/reliability.md). GESTURE_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer in every object
# and program (`./setup.sh asan` builds build-asan with it and runs the suite). GESTURE_FUZZ: the libFuzzer
# targets of tests/fuzz (clang only); every object then also gets libFuzzer's coverage instrumentation.
option(GESTURE_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
option(GESTURE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; implies the sanitizers)" OFF)
if(GESTURE_SANITIZE OR GESTURE_FUZZ)
  set(_gesture_san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${_gesture_san})
  add_link_options(${_gesture_san})
endif()
if(GESTURE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GESTURE_FUZZ needs clang (libFuzzer): -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Absolute paths of the shipped data folders, so binaries and tests find them from any working directory.
set(GESTURE_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}")

find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)

if(GESTURE_WITH_GL)
  find_package(mujoco REQUIRED)
  # Debian's libmujoco-dev 2.2.2 exports a libqhull_r include directory that may not exist; drop it.
  get_target_property(_mj_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(_mj_inc_ok)
  foreach(_d IN LISTS _mj_inc)
    if(EXISTS "${_d}")
      list(APPEND _mj_inc_ok "${_d}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mj_inc_ok}")
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
endif()

if(GESTURE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

# Eigen numerics (the predictor engine, the BERT encoder): OpenMP threads for Eigen's products where available,
# and optional architecture flags. The default build stays portable (x86-64 baseline, SSE2); set e.g.
# -DGESTURE_PREDICTOR_ARCH_FLAGS=-march=native to let Eigen use AVX2/FMA on the machine that runs it. The flags are
# PUBLIC: Eigen's templates must be compiled one way in every object of the program.
set(GESTURE_PREDICTOR_ARCH_FLAGS "" CACHE STRING "Extra compiler flags for the Eigen engines, e.g. -march=native")
find_package(OpenMP COMPONENTS CXX)
function(gesture_eigen_target target)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(${target} PUBLIC OpenMP::OpenMP_CXX)
  endif()
  if(GESTURE_PREDICTOR_ARCH_FLAGS)
    separate_arguments(_arch UNIX_COMMAND "${GESTURE_PREDICTOR_ARCH_FLAGS}")
    target_compile_options(${target} PUBLIC ${_arch})
  endif()
endfunction()

add_subdirectory(src)
if(GESTURE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(GESTURE_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
