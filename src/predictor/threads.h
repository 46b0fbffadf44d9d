// The process-wide thread count of the predictor's numerics: Eigen's products (Eigen::setNbThreads) and the
// engine's OpenMP regions (omp_set_num_threads). One call sets both, so no caller touches the libraries' globals:
//
//   gesture::predictor::SetComputeThreads(1);  // before forking render processes, or for one-thread latency
//
// Results never depend on it (the engine's are bitwise those of one thread); only speed and the number of tile
// workspaces a PerceiverState allocates by default do.
#pragma once

namespace gesture::predictor {

// `threads` >= 1. Throws Error "predictor.threads" otherwise.
void SetComputeThreads(int threads);

// Eigen's current thread count (what Forward runs on at most).
int ComputeThreads();

}  // namespace gesture::predictor
