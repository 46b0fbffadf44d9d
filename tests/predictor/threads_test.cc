// predictor::SetComputeThreads: one call sets Eigen's and OpenMP's thread counts; below one thread is an error.
#include "predictor/threads.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "support/error_id.h"

namespace gesture::predictor {
namespace {

TEST(ThreadsTest, SetsEigenAndOpenMpTogether) {
  for (const int threads : {3, 1}) {
    SetComputeThreads(threads);
    EXPECT_EQ(ComputeThreads(), threads);
    EXPECT_EQ(Eigen::nbThreads(), threads);
#ifdef _OPENMP
    EXPECT_EQ(omp_get_max_threads(), threads);
#endif
  }
}

TEST(ThreadsTest, RefusesFewerThanOneThread) {
  SetComputeThreads(2);
  EXPECT_EQ(testing::ErrorWhat([] { SetComputeThreads(0); }),
            "[gesture.predictor.threads] threads: expected at least 1 thread, got 0");
  EXPECT_EQ(ComputeThreads(), 2) << "a refused count leaves the setting as it was";
}

}  // namespace
}  // namespace gesture::predictor
