// The "predictor" section of `gesture bench`: the Perceiver engine's Forward (random weights: the cost does not
// depend on their values) for the paper's selected configuration at several sentence lengths and thread counts,
// the Table I grid next to the paper's GFLOPs, the machine's sgemm peak measured in the same run (OpenBLAS when
// the build found it, Eigen's own GEMM and the engine's gemm kernel), and libtorch's forward of the same weights when
// the build has torch.
//
// FLOPs are those of predictor::CountFlops(config, words).model: the network as defined (what ReferenceForward
// computes per word; matrix products only, 2 per multiply-add), not what Forward executes (less: it shares the
// sentence part between the words). "GFLOP/s" below is always model FLOPs x words / wall time.
#pragma once

#include <string>
#include <vector>

#include "bench/bench.h"
#include "predictor/perceiver.h"

namespace gesture::bench {

// Table I of the paper (seed-paper.tex, tab:model_size): GFLOPs and latency per configuration.
struct PaperTableRow {
  int depth = 0, blocks = 0;
  double gflops = 0.0, latency_ms = 0.0;
};
const std::vector<PaperTableRow>& PaperTableI();

struct SgemmPeak {
  std::string library;     // "openblas", "eigen" or "gesture_gemm"
  std::string kernel;      // OpenBLAS: openblas_get_corename() (the kernels its dispatch chose); Eigen: SIMD set;
                           // gesture_gemm: "AVX-512 12x32" or "Eigen fallback" (src/gemm/gemm.h)
  bool available = false;  // false: not built in (OpenBLAS not found by CMake)
  int size = 0, threads = 0;
  double median_ms = 0.0, gflops = 0.0;  // 2 size^3 / median
};
// C = A B^T for random single-precision size x size matrices, row-major, warm-up then `repeats` timed calls.
SgemmPeak MeasureOpenBlasSgemm(int size, int threads, int repeats);
SgemmPeak MeasureEigenSgemm(int size, int threads, int repeats);
// The engine's own kernel (gemm::LinearForward): B packed once before timing (as the engine's weights are), the
// rows of A split across `threads` OpenMP threads, one single-threaded call each.
SgemmPeak MeasureGemmSgemm(int size, int threads, int repeats);

struct ForwardTiming {
  int words = 0, threads = 0;
  double median_ms = 0.0, min_ms = 0.0;
  double model_gflops = 0.0;     // CountFlops().model x words / median
  double executed_gflops = 0.0;  // CountFlops().executed x words / median (for reference)
};
// Forward of one sentence of `words` random words on `threads` threads (Eigen::setNbThreads).
ForwardTiming TimeForward(const predictor::PerceiverModel& model, int words, int threads, int warmup, int repeats,
                          uint64_t seed);
// One sentence's inputs: [words x M] rows (h_s, e_n), every row with the same h_s (standard normal values).
predictor::Matrix RandomSentenceInputs(const predictor::ArchitectureConfig& arch, int words, uint64_t seed);

Section PredictorSection();

}  // namespace gesture::bench
