#include "train/torch_bench.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>

#include "core/error.h"
#include "train/torch_model.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace gesture::train {

TorchForwardTiming TimeTorchForward(const predictor::ArchitectureConfig& arch,
                                    const predictor::PerceiverWeights& weights, const predictor::Matrix& inputs,
                                    const TorchForwardParams& params) {
  if (inputs.cols() != arch.input_tokens() || inputs.rows() < 1)
    throw Error("predictor.input", "torch bench inputs are [" + std::to_string(inputs.rows()) + " x " +
                                       std::to_string(inputs.cols()) + "], expected [W >= 1 x " +
                                       std::to_string(arch.input_tokens()) + "]");
  if (params.threads < 1 || params.repeats < 1 || params.warmup < 0)
    throw Error("bench.params", "torch bench needs threads >= 1, repeats >= 1, warmup >= 0");
  const int previous_threads = at::get_num_threads();
#ifdef _OPENMP
  const int previous_omp = omp_get_max_threads();
#endif
  at::set_num_threads(params.threads);

  TorchForwardTiming out;
  {
    c10::InferenceMode inference;
    TorchPerceiver model(arch, weights);
    model.UseReferenceOps(params.libtorch_ops);
    const torch::Tensor x = TensorFromMatrix(inputs);
    std::pair<torch::Tensor, torch::Tensor> y;
    for (int i = 0; i < params.warmup; ++i) y = model.Forward(x);
    out.threads = at::get_num_threads();
#ifdef _OPENMP
    out.omp_max_threads = omp_get_max_threads();
#endif
    for (int i = 0; i < params.repeats; ++i) {
      const auto start = std::chrono::steady_clock::now();
      y = model.Forward(x);
      // the outputs exist once Forward returns (CPU tensors are computed eagerly)
      out.samples_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    out.outputs = ProbabilityRows(y);
  }
  std::vector<double> sorted = out.samples_ms;
  std::sort(sorted.begin(), sorted.end());
  out.median_ms = sorted[sorted.size() / 2];
  out.min_ms = sorted.front();

  at::set_num_threads(previous_threads);
#ifdef _OPENMP
  omp_set_num_threads(previous_omp);
#endif
  return out;
}

}  // namespace gesture::train
