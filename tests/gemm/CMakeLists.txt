gesture_add_test(gemm gemm LIBS gesture_gemm)
