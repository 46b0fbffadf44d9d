#include "bench/predictor_bench.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <memory>
#include <random>

#include "core/error.h"
#include "gemm/gemm.h"
#include "train/torch_bench.h"

#ifdef GESTURE_HAVE_OPENBLAS
#include <cblas.h>
#endif
#ifdef _OPENMP
#include <omp.h>
#endif

namespace gesture::bench {
namespace {

using predictor::ArchitectureConfig;
using predictor::Matrix;
using predictor::PerceiverModel;

std::string EigenSimd() {
#if defined(EIGEN_VECTORIZE_AVX512)
  return "AVX-512";
#elif defined(EIGEN_VECTORIZE_AVX2)
  return "AVX2";
#elif defined(EIGEN_VECTORIZE_AVX)
  return "AVX";
#elif defined(EIGEN_VECTORIZE_SSE2)
  return "SSE2";
#else
  return "scalar";
#endif
}

nlohmann::json ArchJson(const ArchitectureConfig& a) {
  return {{"num_latents", a.num_latents},
          {"latent_dim", a.latent_dim},
          {"cross_heads", a.cross_heads},
          {"cross_head_dim", a.cross_head_dim},
          {"self_heads", a.self_heads},
          {"depth", a.depth},
          {"self_blocks_per_depth", a.self_blocks_per_depth},
          {"fourier_bands", a.fourier_bands},
          {"ffn_width", a.ffn_width},
          {"sentence_dim", a.sentence_dim},
          {"word_dim", a.word_dim}};
}

nlohmann::json TimingJson(const ForwardTiming& t) {
  return {{"words", t.words},
          {"threads", t.threads},
          {"median_ms", t.median_ms},
          {"min_ms", t.min_ms},
          {"model_gflops_per_s", t.model_gflops},
          {"executed_gflops_per_s", t.executed_gflops}};
}

nlohmann::json PeakJson(const SgemmPeak& p) {
  if (!p.available) return {{"library", p.library}, {"available", false}};
  return {{"library", p.library}, {"available", true},        {"kernel", p.kernel},      {"size", p.size},
          {"threads", p.threads}, {"median_ms", p.median_ms}, {"gflops_per_s", p.gflops}};
}

}  // namespace

const std::vector<PaperTableRow>& PaperTableI() {
  // seed-paper.tex, Table "Performance and computational cost across model configurations" (tab:model_size).
  static const std::vector<PaperTableRow> rows = {
      {1, 1, 0.55, 1.16}, {1, 2, 0.78, 1.74}, {1, 4, 1.55, 2.45}, {1, 8, 2.90, 4.02},
      {2, 1, 1.09, 2.16}, {2, 2, 1.77, 3.20}, {2, 4, 3.11, 4.46}, {2, 8, 5.79, 8.39},
  };
  return rows;
}

SgemmPeak MeasureOpenBlasSgemm(int size, int threads, int repeats) {
  SgemmPeak p;
  p.library = "openblas";
  p.size = size;
  p.threads = threads;
#ifdef GESTURE_HAVE_OPENBLAS
  p.available = true;
  p.kernel = openblas_get_corename();
  openblas_set_num_threads(threads);
  const Matrix a = Matrix::Random(size, size), b = Matrix::Random(size, size);
  Matrix c(size, size);
  const auto samples = TimeCalls(
      [&] {
        cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, size, size, size, 1.0f, a.data(), size, b.data(), size,
                    0.0f, c.data(), size);
      },
      1, repeats);
  p.median_ms = Median(samples);
  p.gflops = 2.0 * size * size * static_cast<double>(size) / (p.median_ms * 1e-3) / 1e9;
#else
  (void)repeats;
#endif
  return p;
}

SgemmPeak MeasureEigenSgemm(int size, int threads, int repeats) {
  SgemmPeak p;
  p.library = "eigen";
  p.available = true;
  p.kernel = EigenSimd();
  p.size = size;
  p.threads = threads;
  const int previous = Eigen::nbThreads();
  Eigen::setNbThreads(threads);
  const Matrix a = Matrix::Random(size, size), b = Matrix::Random(size, size);
  Matrix c(size, size);
  const auto samples = TimeCalls([&] { c.noalias() = a * b.transpose(); }, 1, repeats);
  Eigen::setNbThreads(previous);
  p.median_ms = Median(samples);
  p.gflops = 2.0 * size * size * static_cast<double>(size) / (p.median_ms * 1e-3) / 1e9;
  return p;
}

SgemmPeak MeasureGemmSgemm(int size, int threads, int repeats) {
  SgemmPeak p;
  p.library = "gesture_gemm";
  p.available = true;
  p.kernel = gemm::kHaveKernel ? "AVX-512 " + std::to_string(gemm::kRows) + "x" + std::to_string(gemm::kCols)
                               : std::string("Eigen fallback");
  p.size = size;
  p.threads = threads;
  const Matrix a = Matrix::Random(size, size), b = Matrix::Random(size, size);
  const gemm::PackedWeights packed(b.data(), size, size, size);
  Matrix c(size, size);
  auto share = [&](int part, int parts) {  // row range of one thread, cut at multiples of the register tile
    const int tiles = (size + gemm::kRows - 1) / gemm::kRows;
    const int t0 = static_cast<int>(static_cast<int64_t>(tiles) * part / parts);
    const int t1 = static_cast<int>(static_cast<int64_t>(tiles) * (part + 1) / parts);
    return std::pair<int, int>{std::min(size, t0 * gemm::kRows), std::min(size, t1 * gemm::kRows)};
  };
  auto rows = [&](int part, int parts) {
    const auto [r0, r1] = share(part, parts);
    gemm::LinearForward({a.data() + static_cast<ptrdiff_t>(r0) * size, r1 - r0, size}, packed, nullptr,
                        {c.data() + static_cast<ptrdiff_t>(r0) * size, size}, false);
  };
  const auto samples = TimeCalls(
      [&] {
#ifdef _OPENMP
        if (threads > 1) {
#pragma omp parallel num_threads(threads)
          rows(omp_get_thread_num(), omp_get_num_threads());
          return;
        }
#endif
        rows(0, 1);
      },
      1, repeats);
  p.median_ms = Median(samples);
  p.gflops = 2.0 * size * size * static_cast<double>(size) / (p.median_ms * 1e-3) / 1e9;
  return p;
}

Matrix RandomSentenceInputs(const ArchitectureConfig& a, int words, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Matrix x(words, a.input_tokens());
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = normal(rng);
  for (int w = 1; w < words; ++w) x.row(w).head(a.sentence_dim) = x.row(0).head(a.sentence_dim);
  return x;
}

namespace {

// Forward on `inputs` ([W x M]); returns [W x 2].
Matrix RunForward(const PerceiverModel& model, predictor::PerceiverState& state, const Matrix& inputs,
                  std::vector<float>& sentence, Matrix& e_n, std::vector<float>& p, std::vector<float>& q) {
  const auto& a = model.config();
  const int words = static_cast<int>(inputs.rows());
  predictor::Forward(model, state, sentence, e_n.data(), words, p, q);
  Matrix out(words, 2);
  for (int w = 0; w < words; ++w) out.row(w) << p[static_cast<size_t>(w)], q[static_cast<size_t>(w)];
  (void)a;
  return out;
}

struct ForwardRunner {
  const PerceiverModel& model;
  Matrix inputs, e_n;
  std::vector<float> sentence, p, q;
  predictor::PerceiverState state;

  ForwardRunner(const PerceiverModel& m, int words, int max_threads, uint64_t seed)
      : model(m),
        inputs(RandomSentenceInputs(m.config(), words, seed)),
        state(m, predictor::kDefaultTileWords, max_threads) {
    const auto& a = m.config();
    sentence.assign(inputs.row(0).data(), inputs.row(0).data() + a.sentence_dim);
    e_n = inputs.rightCols(a.word_dim);
    p.resize(static_cast<size_t>(words));
    q.resize(static_cast<size_t>(words));
  }
  Matrix Run() { return RunForward(model, state, inputs, sentence, e_n, p, q); }
};

}  // namespace

ForwardTiming TimeForward(const PerceiverModel& model, int words, int threads, int warmup, int repeats, uint64_t seed) {
  if (words < 1 || threads < 1 || repeats < 1 || warmup < 0)
    throw Error("bench.params", "forward timing needs words >= 1, threads >= 1, repeats >= 1, warmup >= 0");
  ForwardRunner runner(model, words, threads, seed);
  const int previous = Eigen::nbThreads();
  Eigen::setNbThreads(threads);
  const auto samples = TimeCalls([&] { runner.Run(); }, warmup, repeats);
  Eigen::setNbThreads(previous);
  ForwardTiming t;
  t.words = words;
  t.threads = threads;
  t.median_ms = Median(samples);
  t.min_ms = *std::min_element(samples.begin(), samples.end());
  const auto flops = predictor::CountFlops(model.config(), words);
  t.model_gflops = flops.model * words / (t.median_ms * 1e-3) / 1e9;
  t.executed_gflops = flops.executed * words / (t.median_ms * 1e-3) / 1e9;
  return t;
}

namespace {

nlohmann::json RunPredictorSection(const BenchParams& params, std::ostream& out) {
  nlohmann::json j;
  const ArchitectureConfig& a = params.arch;
  a.Validate();
  const PerceiverModel model(a, predictor::RandomWeights(a, params.seed));
  const auto flops = predictor::CountFlops(a, params.reference_words);
  j["config"] = ArchJson(a);
  j["model_gflop_per_word"] = flops.model / 1e9;
  j["executed_gflop_per_word"] = flops.executed / 1e9;
  j["executed_words"] = params.reference_words;
  j["eigen_simd"] = EigenSimd();
  j["repeats"] = params.repeats;

  out << "Perceiver Forward, configuration: depth " << a.depth << ", SA " << a.self_blocks_per_depth << ", "
      << a.num_latents << " latents x " << a.latent_dim << ", " << a.cross_heads << " cross head(s), " << a.self_heads
      << " self heads, FFN " << a.ffn_width << "; random weights; Eigen " << EigenSimd() << "; median of "
      << params.repeats << " calls\n";
  out << "FLOPs as defined (CountFlops().model): " << Fixed(flops.model / 1e9, 3)
      << " GFLOP/word (executed by Forward at " << params.reference_words
      << " words: " << Fixed(flops.executed / 1e9, 3) << ")\n\n";
  out << "  words  threads  median ms   min ms   GFLOP/s\n";
  std::map<std::pair<int, int>, ForwardTiming> selected;
  j["selected"] = nlohmann::json::array();
  for (int words : params.words) {
    for (int threads : params.threads) {
      const ForwardTiming t = TimeForward(model, words, threads, params.warmup, params.repeats, params.seed);
      selected[{words, threads}] = t;
      j["selected"].push_back(TimingJson(t));
      out << "  " << std::setw(5) << words << "  " << std::setw(7) << threads << "  " << std::setw(9)
          << Fixed(t.median_ms, 2) << "  " << std::setw(7) << Fixed(t.min_ms, 2) << "  " << std::setw(8)
          << Fixed(t.model_gflops, 1) << "\n";
    }
  }
  // thread scaling: the lowest thread count against each higher one
  j["scaling"] = nlohmann::json::array();
  if (params.threads.size() >= 2) {
    const int lo = *std::min_element(params.threads.begin(), params.threads.end());
    out << "\nThread scaling (median " << lo << " thread(s) / median n threads):";
    for (int words : params.words) {
      for (int threads : params.threads) {
        if (threads == lo) continue;
        const double s = selected[{words, lo}].median_ms / selected[{words, threads}].median_ms;
        j["scaling"].push_back({{"words", words}, {"from_threads", lo}, {"to_threads", threads}, {"speedup", s}});
        out << "  " << words << " words " << lo << "->" << threads << ": " << Fixed(s, 2) << "x";
      }
    }
    out << "\n";
  }

  // sgemm peak, same run
  const int rt = params.reference_threads;
  out << "\nsgemm " << params.gemm_size << "^3 (C = A B^T, single precision), median of 5:\n";
  nlohmann::json peaks = nlohmann::json::array();
  double peak = 0.0;
  std::string peak_name;
  double openblas_peak = 0.0, eigen_peak = 0.0, gemm_peak = 0.0;
  std::vector<int> gemm_threads = {1};
  if (rt != 1) gemm_threads.push_back(rt);
  for (int threads : gemm_threads) {
    for (int library = 0; library < 3; ++library) {
      const SgemmPeak p = library == 0   ? MeasureOpenBlasSgemm(params.gemm_size, threads, 5)
                          : library == 1 ? MeasureEigenSgemm(params.gemm_size, threads, 5)
                                         : MeasureGemmSgemm(params.gemm_size, threads, 5);
      peaks.push_back(PeakJson(p));
      if (!p.available) {
        if (threads == 1) out << "  OpenBLAS: not in this build (install libopenblas-openmp-dev and reconfigure)\n";
        continue;
      }
      static const char* const kNames[] = {"OpenBLAS", "Eigen", "gemm"};
      out << "  " << std::setw(8) << kNames[library] << " (" << p.kernel << " kernels), " << threads
          << " thread(s): " << Fixed(p.gflops, 1) << " GFLOP/s\n";
      if (threads != rt) continue;
      (library == 0 ? openblas_peak : library == 1 ? eigen_peak : gemm_peak) = p.gflops;
      if (p.gflops > peak) {
        peak = p.gflops;
        peak_name = p.library;
      }
    }
  }
  j["sgemm"] = peaks;
  const ForwardTiming& ref = selected.count({params.reference_words, rt})
                                 ? selected[{params.reference_words, rt}]
                                 : (selected[{params.reference_words, rt}] = TimeForward(
                                        model, params.reference_words, rt, params.warmup, params.repeats, params.seed));
  nlohmann::json pct = {{"words", params.reference_words},
                        {"threads", rt},
                        {"forward_model_gflops_per_s", ref.model_gflops},
                        {"peak_gflops_per_s", peak},
                        {"peak_library", peak_name},
                        {"percent_of_peak", 100.0 * ref.model_gflops / peak},
                        {"percent_of_eigen", 100.0 * ref.model_gflops / eigen_peak},
                        {"percent_of_gesture_gemm", 100.0 * ref.model_gflops / gemm_peak}};
  if (openblas_peak > 0.0) pct["percent_of_openblas"] = 100.0 * ref.model_gflops / openblas_peak;
  j["percent_of_peak"] = pct;
  out << "  Forward, " << params.reference_words << " words, " << rt << " threads: " << Fixed(ref.model_gflops, 1)
      << " GFLOP/s = " << Fixed(100.0 * ref.model_gflops / peak, 1) << "% of the peak (" << peak_name << ")";
  if (openblas_peak > 0.0) out << "; " << Fixed(100.0 * ref.model_gflops / openblas_peak, 1) << "% of OpenBLAS";
  out << "; " << Fixed(100.0 * ref.model_gflops / eigen_peak, 1) << "% of Eigen; "
      << Fixed(100.0 * ref.model_gflops / gemm_peak, 1) << "% of gemm\n";

  // libtorch, same weights and inputs
  nlohmann::json torch = {{"available", train::kTorchBenchAvailable}};
  if constexpr (train::kTorchBenchAvailable) {
    if (params.torch) {
      const Matrix inputs = RandomSentenceInputs(a, params.reference_words, params.seed);
      ForwardRunner runner(model, params.reference_words, rt, params.seed);
      Eigen::setNbThreads(rt);
      const Matrix ours = runner.Run();
      Eigen::setNbThreads(1);
      constexpr int kPairedRounds = 3;
      out << "\nlibtorch forward (train::TorchPerceiver, InferenceMode), same weights, " << params.reference_words
          << " words:\n";
      torch["runs"] = nlohmann::json::array();
      std::vector<int> torch_threads = {1};
      if (rt != 1) torch_threads.push_back(rt);
      double torch_ref = 0.0;
      for (int threads : torch_threads) {
        // The engine and libtorch are timed in alternating rounds (engine, libtorch, engine, ...), so both see the
        // same machine: this VM's speed drifts by up to ~20% within minutes, which moved ratios taken minutes
        // apart by as much. The ratio is of the pooled medians.
        train::TorchForwardParams tp;
        tp.threads = threads;
        tp.repeats = params.repeats;
        train::TorchForwardTiming t;
        std::vector<double> engine_samples, torch_samples;
        for (int round = 0; round < kPairedRounds; ++round) {
          Eigen::setNbThreads(threads);
          const auto e = TimeCalls([&] { runner.Run(); }, round == 0 ? params.warmup : 1, params.repeats);
          Eigen::setNbThreads(1);
          engine_samples.insert(engine_samples.end(), e.begin(), e.end());
          tp.warmup = round == 0 ? params.warmup + 1 : 1;
          t = train::TimeTorchForward(a, model.weights(), inputs, tp);
          torch_samples.insert(torch_samples.end(), t.samples_ms.begin(), t.samples_ms.end());
        }
        const double diff = (t.outputs - ours).cwiseAbs().maxCoeff();
        const double torch_ms = Median(torch_samples), engine_ms = Median(engine_samples);
        const double ratio = torch_ms / engine_ms;
        torch["runs"].push_back({{"threads", threads},
                                 {"torch_intra_op_threads", t.threads},
                                 {"omp_max_threads", t.omp_max_threads},
                                 {"median_ms", torch_ms},
                                 {"min_ms", *std::min_element(torch_samples.begin(), torch_samples.end())},
                                 {"engine_median_ms", engine_ms},
                                 {"rounds", kPairedRounds},
                                 {"speedup", ratio},
                                 {"max_abs_output_difference", diff}});
        out << "  " << threads << " thread(s): " << Fixed(torch_ms, 2) << " ms (intra-op threads " << t.threads
            << ", OpenMP max " << t.omp_max_threads << "); engine " << Fixed(engine_ms, 2) << " ms in the same "
            << kPairedRounds << " rounds: " << Fixed(ratio, 2) << "x faster; outputs agree within "
            << std::setprecision(2) << std::scientific << diff << std::defaultfloat << "\n";
        if (threads == rt) torch_ref = ratio;
      }
      torch["speedup"] = torch_ref;
      if (torch_threads.size() == 2)
        torch["torch_scaling"] = torch["runs"][0]["median_ms"].get<double>() /
                                 torch["runs"][1]["median_ms"].get<double>();
    } else {
      out << "\nlibtorch: skipped (--no-torch)\n";
    }
  } else {
    out << "\nlibtorch: not in this build (configure with -DGESTURE_WITH_TORCH=ON, libtorch-dev installed, to time "
           "it)\n";
  }
  j["torch"] = torch;

  // Table I grid
  out << "\nTable I grid, " << params.grid_words << " words, " << params.grid_threads
      << " threads (GFLOP/word: ours as defined | paper's Table I; latency: ours per sentence | paper's):\n";
  out << "  depth  SA   median ms   GFLOP/s   GFLOP/word ours | paper   paper ms\n";
  j["grid"] = nlohmann::json::array();
  for (int depth : params.grid_depths) {
    for (int blocks : params.grid_blocks) {
      ArchitectureConfig g = a;
      g.depth = depth;
      g.self_blocks_per_depth = blocks;
      const PerceiverModel gm(g, predictor::RandomWeights(g, params.seed));
      const ForwardTiming t =
          TimeForward(gm, params.grid_words, params.grid_threads, params.warmup, params.repeats, params.seed);
      const auto f = predictor::CountFlops(g, params.grid_words);
      const PaperTableRow* paper = nullptr;
      for (const auto& r : PaperTableI())
        if (r.depth == depth && r.blocks == blocks) paper = &r;
      nlohmann::json row = TimingJson(t);
      row["depth"] = depth;
      row["blocks"] = blocks;
      row["model_gflop_per_word"] = f.model / 1e9;
      row["executed_gflop_per_word"] = f.executed / 1e9;
      if (paper) {
        row["paper_gflops"] = paper->gflops;
        row["paper_latency_ms"] = paper->latency_ms;
      }
      j["grid"].push_back(row);
      out << "  " << std::setw(5) << depth << "  " << std::setw(2) << blocks << "  " << std::setw(10)
          << Fixed(t.median_ms, 2) << "  " << std::setw(8) << Fixed(t.model_gflops, 1) << "   " << std::setw(10)
          << Fixed(f.model / 1e9, 3) << " | " << (paper ? Fixed(paper->gflops, 2) : std::string("-")) << "   "
          << std::setw(8) << (paper ? Fixed(paper->latency_ms, 2) : std::string("-")) << "\n";
    }
  }
  return j;
}

}  // namespace

Section PredictorSection() {
  return {
      "predictor",
      "predictor: the Perceiver engine's Forward (src/predictor/perceiver.h), random weights, one sentence.\n"
      "  median ms / min ms   wall time of one Forward call (one sentence of `words` words), median and minimum\n"
      "                       of --repeats calls after warm-up; threads = Eigen::setNbThreads (words split\n"
      "                       across threads, tiles of one word per thread).\n"
      "  GFLOP/s              CountFlops(config, words).model x words / median: the network's matrix-product\n"
      "                       FLOPs as defined (per word, as ReferenceForward computes them; 2 per multiply-add;\n"
      "                       LayerNorm, softmax, GELU not counted), not the fewer FLOPs Forward executes.\n"
      "  thread scaling       median at the lowest thread count / median at each higher one.\n"
      "  sgemm                C = A B^T, 2048^3 single precision, median of 5: OpenBLAS (cblas_sgemm, the\n"
      "                       kernels its runtime dispatch chose, e.g. Haswell = AVX2) when the build found\n"
      "                       it, Eigen's own GEMM as compiled here, and the engine's kernel (gemm::LinearForward,\n"
      "                       src/gemm/gemm.h: B packed once outside the timing, rows split across threads).\n"
      "                       The peak is the fastest of the three at the reference thread count; % of peak =\n"
      "                       Forward GFLOP/s (reference words and threads) / peak.\n"
      "  libtorch             train::TorchPerceiver forward (torch::InferenceMode, at::set_num_threads) on the\n"
      "                       same weights and inputs, timed in 3 rounds that alternate with the engine\n"
      "                       (--repeats calls each, same thread count), so both see the same machine;\n"
      "                       speed-up = median of libtorch's calls / median of the engine's calls in those\n"
      "                       rounds; outputs agree = max |sigmoid difference|.\n"
      "                       Only in builds with -DGESTURE_WITH_TORCH=ON.\n"
      "  Table I grid         depth x SA blocks at the grid's words and threads: our median, GFLOP/s, model\n"
      "                       GFLOP per word beside the paper's Table I GFLOPs and latency (the paper's\n"
      "                       machine and counting; docs/predictor.md explains the gap).",
      RunPredictorSection};
}

}  // namespace gesture::bench
