# Linear-layer products with pre-packed weights (AVX-512 kernel; Eigen's product in portable builds), GL-free.
add_library(gesture_gemm STATIC gemm.cc)
target_link_libraries(gesture_gemm PUBLIC gesture_core PRIVATE Eigen3::Eigen)
# the architecture flags decide which path is compiled (gemm.h: kHaveKernel)
gesture_eigen_target(gesture_gemm)
