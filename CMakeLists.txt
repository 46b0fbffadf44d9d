cmake_minimum_required(VERSION 3.25)
project(gesture_testbed VERSION 0.1.0 LANGUAGES CXX)

# One module per folder under src/, one target each, dependencies one way. The layer order (GESTURE_MODULES) and
# the GL split (GESTURE_GL_MODULES) are in src/CMakeLists.txt, the single source of truth; ctest -L layering checks
# every link and include against them, and docs/architecture.md's module table is generated from them.
option(GESTURE_WITH_GL "Build the MuJoCo/OSMesa modules (sim, render, check)" ON)
option(GESTURE_WITH_TORCH "Build the libtorch trainer (src/train)" OFF)
option(GESTURE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GESTURE_BUILD_BENCHMARKS "Build the Google Benchmark targets" OFF)
option(GESTURE_WITH_PYTHON "Build the Python module gesture (src/python) where pybind11 and Python's headers are found" ON)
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
# One ASan runtime, shared, for every sanitized program and the Python module: the module's unsanitized python3
# must preload it (tests/python), and a program linked with clang's default static runtime refuses to start when
# the shared one is preloaded ("incompatible ASan runtimes"), so the CLI that pytest starts would fail. GCC links
# the shared libasan by default. The fuzz build (no Python module) keeps clang's default.
if(GESTURE_SANITIZE AND NOT GESTURE_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    execute_process(COMMAND "${CMAKE_CXX_COMPILER}" -print-file-name=libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so
                    OUTPUT_VARIABLE GESTURE_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
    get_filename_component(_gesture_asan_dir "${GESTURE_ASAN_RUNTIME}" DIRECTORY)
    add_link_options(-shared-libasan "LINKER:-rpath,${_gesture_asan_dir}")
  else()
    execute_process(COMMAND "${CMAKE_CXX_COMPILER}" -print-file-name=libasan.so
                    OUTPUT_VARIABLE GESTURE_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
endif()
if(GESTURE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GESTURE_FUZZ needs clang (libFuzzer): -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Absolute paths of the shipped data folders, so binaries and tests find them from any working directory.
set(GESTURE_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}")
# The data root compiled into the programs (core DataRoot(); $GESTURE_ROOT overrides it at run time): the source
# tree, or where an installed copy keeps robots/, animations/ and models/ (`./setup.sh image`: /opt/gesture).
set(GESTURE_DATA_ROOT "${GESTURE_SOURCE_ROOT}" CACHE PATH "Data root compiled into the programs (robots/, animations/, models/)")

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

# The Python module (docs/python.md): built where Python's headers (python3-dev) and pybind11 (pybind11-dev) are
# found, like the torch trainer an optional layer on top, but on by default. Debian's interpreter unless told
# otherwise (-DPython3_EXECUTABLE=...): setup.sh installs numpy and pytest for it, and a python3 earlier on PATH
# (pyenv, conda) would have neither. The module links the static gesture_* libraries into a shared object, so
# every object is then compiled position-independent.
set(GESTURE_PYTHON_MODULE OFF)
if(GESTURE_WITH_PYTHON AND GESTURE_FUZZ)
  # The fuzz build makes only the libFuzzer targets.
  message(STATUS "Python module: off (fuzz build)")
elseif(GESTURE_WITH_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the gesture module is built for")
  endif()
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(GESTURE_PYTHON_MODULE ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    message(STATUS "Python module: on (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")
  else()
    message(STATUS "Python module: off (needs python3-dev and pybind11-dev; ./setup.sh installs them)")
  endif()
endif()

# Eigen numerics (the predictor engine, the BERT encoder): OpenMP threads for Eigen's products where available,
# and architecture flags. By default the engines are compiled for the machine that builds them (-march=native:
# AVX2/FMA/AVX-512 where the CPU has them; Eigen's GEMM is 3-5x faster than with the x86-64 SSE2 baseline), so the
# README's plain `cmake -DCMAKE_BUILD_TYPE=Release` gives the fast engine. Packagers building binaries for other
# machines pass -DGESTURE_PORTABLE=ON (x86-64 baseline, runs anywhere, slower). An explicit
# -DGESTURE_PREDICTOR_ARCH_FLAGS="..." (e.g. -march=x86-64-v3) overrides both. The flags are PUBLIC: Eigen's
# templates must be compiled one way in every object that links an engine. Only the Eigen engine targets get them
# (gesture_eigen_target), so the rest of the program's float results do not depend on the build machine.
option(GESTURE_PORTABLE "Compile the Eigen engines for the x86-64 baseline instead of -march=native" OFF)
set(GESTURE_PREDICTOR_ARCH_FLAGS "" CACHE STRING "Compiler flags for the Eigen engines; overrides the -march=native default")
set(_gesture_arch_flags "${GESTURE_PREDICTOR_ARCH_FLAGS}")
if(NOT _gesture_arch_flags AND NOT GESTURE_PORTABLE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native GESTURE_HAVE_MARCH_NATIVE)
  if(GESTURE_HAVE_MARCH_NATIVE)
    set(_gesture_arch_flags -march=native)
  endif()
endif()
if(_gesture_arch_flags)
  message(STATUS "Eigen engines: ${_gesture_arch_flags}")
else()
  message(STATUS "Eigen engines: portable (compiler's default target)")
endif()
# Every object agrees on Eigen's alignment, whatever its instruction set: Eigen's inline aligned_malloc/free and
# the layout of its fixed-size types depend on EIGEN_MAX_ALIGN_BYTES, which Eigen derives from the target (16 for
# SSE2, 64 for AVX-512). With the engines built -march=native and the rest not, one program held two versions of
# those inline functions and the linker kept one of each: ASan saw a buffer from Eigen's offset-aligned malloc
# freed by the plain free (check::PixelPose::Calibrate in the Python module). 64 is what AVX-512 needs and costs
# nothing elsewhere: it changes where buffers start, not the arithmetic.
add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=64)
find_package(OpenMP COMPONENTS CXX)
function(gesture_eigen_target target)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(${target} PUBLIC OpenMP::OpenMP_CXX)
  endif()
  if(_gesture_arch_flags)
    separate_arguments(_arch UNIX_COMMAND "${_gesture_arch_flags}")
    # -ffp-contract=off: the compiler may not fuse a*b+c into one FMA on its own (GCC does by default once FMA
    # exists), so scalar float code rounds as in the portable build (e.g. RandomWeights, which generated the
    # shipped untrained models bit for bit); Eigen's kernels still use FMA explicitly.
    target_compile_options(${target} PUBLIC ${_arch} -ffp-contract=off)
    # GCC 12's AVX-512 intrinsics (_mm512_undefined_ps: `__m512 __Y = __Y;`) trip -Wmaybe-uninitialized in every
    # Eigen product (GCC bug 105593, fixed in 13): hundreds of false warnings per file otherwise.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      target_compile_options(${target} PUBLIC -Wno-maybe-uninitialized)
    endif()
  endif()
endfunction()

add_subdirectory(src)
add_subdirectory(tools/layering)
if(GESTURE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(GESTURE_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
