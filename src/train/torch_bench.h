// Timing of the libtorch forward of the Perceiver predictor (train::TorchPerceiver, the trainer's model) on given
// weights, for `gesture bench`'s comparison with the Eigen engine. No torch types here: the bench module includes
// this header in every build and calls it only when kTorchBenchAvailable (GESTURE_HAVE_TORCH, defined by
// gesture_train for its users); torch_bench.cc is compiled only with -DGESTURE_WITH_TORCH=ON.
//
// Usage:
//   gesture::train::TorchForwardParams p;  p.threads = 2;
//   auto t = gesture::train::TimeTorchForward(arch, weights, inputs /* [W x M] rows (h_s, e_n) */, p);
//   t.median_ms;  t.outputs;  // [W x 2] sigmoid(placement), sigmoid(intensity) for a cross-check
#pragma once

#include <vector>

#include "predictor/config.h"
#include "predictor/perceiver.h"

namespace gesture::train {

#ifdef GESTURE_HAVE_TORCH
inline constexpr bool kTorchBenchAvailable = true;
#else
inline constexpr bool kTorchBenchAvailable = false;
#endif

struct TorchForwardParams {
  int threads = 2;   // at::set_num_threads (libtorch's intra-op pool; the Debian build's is OpenMP)
  int warmup = 3;    // untimed calls first (allocator, OpenBLAS buffers, thread start)
  int repeats = 11;  // timed calls; the median is reported
  // libtorch's own linear/matmul (nn.Linear's addmm through Debian's OpenBLAS), as a PyTorch user runs the
  // network; false: the trainer's oneDNN sgemm kernels (TorchPerceiver::UseReferenceOps(false)).
  bool libtorch_ops = true;
};

struct TorchForwardTiming {
  int threads = 0;                 // what at::get_num_threads() reported during the timing
  int omp_max_threads = 0;         // omp_get_max_threads() during the timing (0 without OpenMP)
  std::vector<double> samples_ms;  // wall time per forward call, in call order
  double median_ms = 0.0, min_ms = 0.0;
  predictor::Matrix outputs;  // [W x 2] sigmoid(placement logit), sigmoid(intensity logit) of the last call
};

// Times TorchPerceiver(arch, weights).Forward(inputs) under torch::InferenceMode (no autograd), batch = the W
// rows of `inputs` ([W x M], M = arch.input_tokens(); one sentence: every row starts with the same h_s), wall
// clock per call, plus the sigmoid outputs. Restores libtorch's and OpenMP's previous thread counts on return.
// Only with kTorchBenchAvailable (otherwise not defined: calling it does not link).
TorchForwardTiming TimeTorchForward(const predictor::ArchitectureConfig& arch,
                                    const predictor::PerceiverWeights& weights, const predictor::Matrix& inputs,
                                    const TorchForwardParams& params);

}  // namespace gesture::train
