# gesture bench (GL-free): performance figures of the predictor engine (against the sgemm peak and libtorch) and
# of start-up. OpenBLAS (Debian libopenblas-openmp-dev, pkg-config "openblas") is optional: without it the sgemm
# peak is Eigen's GEMM only. libtorch timing comes from gesture_train when it was built with torch.
add_library(gesture_bench STATIC bench.cc predictor_bench.cc startup_bench.cc)
target_link_libraries(gesture_bench PUBLIC gesture_predictor gesture_gemm gesture_text gesture_core
                      nlohmann_json::nlohmann_json PRIVATE $<TARGET_NAME_IF_EXISTS:gesture_train>)
gesture_eigen_target(gesture_bench)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(GESTURE_OPENBLAS QUIET IMPORTED_TARGET openblas)
endif()
if(GESTURE_OPENBLAS_FOUND)
  target_link_libraries(gesture_bench PRIVATE PkgConfig::GESTURE_OPENBLAS)
  target_compile_definitions(gesture_bench PRIVATE GESTURE_HAVE_OPENBLAS=1)
  message(STATUS "gesture bench: OpenBLAS ${GESTURE_OPENBLAS_VERSION} for the sgemm peak")
else()
  message(STATUS "gesture bench: OpenBLAS not found (libopenblas-openmp-dev); sgemm peak from Eigen only")
endif()
