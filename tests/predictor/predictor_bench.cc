// Utterance latency of the Perceiver engine (Forward) for the paper's selected configuration and the Table I
// grid (depth {1,2} x self-attention blocks {1,2,4,8}), 5/20/40 words, one thread and all threads.
//   cmake -B build -DGESTURE_BUILD_BENCHMARKS=ON      (the engine is built -march=native unless -DGESTURE_PORTABLE=ON)
//   build/tests/predictor/predictor_bench --benchmark_counters_tabular=true
// The figures against the sgemm peak and libtorch (measured in the same run) come from `gesture bench` (src/bench/).
// Counters: model_GFLOP_word = matrix-product FLOPs of the network per word (CountFlops().model),
// exec_GFLOP_word = what Forward actually computes per word (sentence work shared), GFLOPs = executed FLOPs per
// second achieved. Time is wall-clock per utterance (one sentence of `words` words).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <map>
#include <memory>
#include <random>
#include <thread>

#include "predictor/perceiver.h"

namespace {

using gesture::predictor::ArchitectureConfig;
using gesture::predictor::PerceiverModel;

const PerceiverModel& ModelFor(int depth, int blocks) {
  static std::map<std::pair<int, int>, std::unique_ptr<PerceiverModel>> models;
  auto& slot = models[{depth, blocks}];
  if (!slot) {
    ArchitectureConfig a;  // 128 latents x 256, 1 cross head, 8 self heads, FFN 1024, 32 bands
    a.depth = depth;
    a.self_blocks_per_depth = blocks;
    slot = std::make_unique<PerceiverModel>(a, gesture::predictor::RandomWeights(a, 1));
  }
  return *slot;
}

int AllThreads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

void BM_Utterance(benchmark::State& state) {
  const int depth = static_cast<int>(state.range(0)), blocks = static_cast<int>(state.range(1));
  const int words = static_cast<int>(state.range(2));
  const int threads = state.range(3) == 0 ? AllThreads() : static_cast<int>(state.range(3));
  Eigen::setNbThreads(threads);
  const PerceiverModel& model = ModelFor(depth, blocks);
  const auto& a = model.config();
  gesture::predictor::PerceiverState work(model, static_cast<int>(state.range(4)));
  std::mt19937 rng(1);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::vector<float> sentence(static_cast<size_t>(a.sentence_dim)), e_n(static_cast<size_t>(words * a.word_dim));
  for (float& v : sentence) v = normal(rng);
  for (float& v : e_n) v = normal(rng);
  std::vector<float> placement(static_cast<size_t>(words)), intensity(static_cast<size_t>(words));
  for (auto _ : state) {
    gesture::predictor::Forward(model, work, sentence, e_n.data(), words, placement, intensity);
    benchmark::DoNotOptimize(placement.data());
    benchmark::ClobberMemory();
  }
  const auto flops = gesture::predictor::CountFlops(a, words);
  state.counters["threads"] = threads;
  state.counters["model_GFLOP_word"] = flops.model / 1e9;
  state.counters["exec_GFLOP_word"] = flops.executed / 1e9;
  state.counters["GFLOPs"] =
      benchmark::Counter(flops.executed * words / 1e9, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel("depth " + std::to_string(depth) + " SA " + std::to_string(blocks) +
                 (depth == 1 && blocks == 1 ? " (selected)" : ""));
}

// The plain reference forward, for the speed-up of the optimized path (selected configuration, one thread).
void BM_Reference(benchmark::State& state) {
  Eigen::setNbThreads(1);
  const int words = static_cast<int>(state.range(0));
  const PerceiverModel& model = ModelFor(1, 1);
  gesture::predictor::Matrix inputs = gesture::predictor::Matrix::Random(words, model.config().input_tokens());
  for (auto _ : state) benchmark::DoNotOptimize(gesture::predictor::ReferenceForward(model, inputs));
  const auto flops = gesture::predictor::CountFlops(model.config(), words);
  state.counters["GFLOPs"] =
      benchmark::Counter(flops.model * words / 1e9, benchmark::Counter::kIsIterationInvariantRate);
}

void UtteranceArgs(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 0}) {
    for (int depth : {1, 2}) {
      for (int blocks : {1, 2, 4, 8}) {
        for (int words : {5, 20, 40}) b->Args({depth, blocks, words, threads, 4});
      }
    }
  }
}

// Tile size sweep for the selected configuration, 40 words, one thread (tile 40 = the whole batch at once).
void TileArgs(benchmark::internal::Benchmark* b) {
  for (int tile : {1, 2, 4, 8, 40}) b->Args({1, 1, 40, 1, tile});
}

BENCHMARK(BM_Utterance)
    ->Name("BM_Tile")
    ->Apply(TileArgs)
    ->ArgNames({"depth", "sa", "words", "threads", "tile"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.3);
BENCHMARK(BM_Utterance)
    ->Apply(UtteranceArgs)
    ->ArgNames({"depth", "sa", "words", "threads", "tile"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.3);
BENCHMARK(BM_Reference)->Arg(5)->Arg(20)->ArgName("words")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.3);

}  // namespace

BENCHMARK_MAIN();
