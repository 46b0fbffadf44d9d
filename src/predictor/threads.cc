#include "predictor/threads.h"

#include <Eigen/Core>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <string>

#include "core/error.h"

namespace gesture::predictor {

void SetComputeThreads(int threads) {
  if (threads < 1) {
    throw Error("predictor.threads", "expected at least 1 thread, got " + std::to_string(threads),
                {.field = "threads"});
  }
  Eigen::setNbThreads(threads);
#ifdef _OPENMP
  omp_set_num_threads(threads);
#endif
}

int ComputeThreads() { return Eigen::nbThreads(); }

}  // namespace gesture::predictor
