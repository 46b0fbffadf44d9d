// Module bench: `gesture bench`: predictor engine, sgemm peak, libtorch and start-up figures, as a table and JSON.
// `gesture bench`: the project's performance figures in one run, as a readable table and a JSON document.
// Sections (each measures in the same process, one after the other, so ratios compare like with like):
//   predictor  the Perceiver engine (src/predictor) against the machine's sgemm peak and libtorch (predictor_bench.h)
//   startup    `gesture predict` start-up: model load, word-vector load, first prediction, child-process wall
// More sections register through RegisterSection (e.g. the pipeline's, from src/cli/cmd_bench.cc behind
// GESTURE_HAVE_SIM, since this module is GL-free): a Section is a name, a --help paragraph and a function that
// prints its table and returns its JSON object.
//
// Usage:
//   gesture::bench::BenchParams params;           // defaults: the selected configuration, the Table I grid
//   gesture::bench::RegisterBuiltinSections();
//   nlohmann::json j = gesture::bench::RunBench(params, {"predictor"}, std::cout);
//   gesture::bench::WriteBenchJson(j, "bench.json");   // atomic
//
// JSON layout (docs/predictor.md, "gesture bench"): {"format": "gesture-bench", "version": 1, "machine": {...},
// "sections": {"<name>": {...}}}. No figure is checked against a threshold here: the bench reports, the reader judges.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "predictor/config.h"

namespace gesture::bench {

struct BenchParams {
  predictor::ArchitectureConfig arch;    // the paper's selected configuration (ArchitectureConfig defaults)
  std::vector<int> words = {5, 20, 40};  // sentence lengths of the selected configuration
  std::vector<int> threads = {1, 2};     // thread counts of the selected configuration
  int grid_words = 20;                   // the Table I grid: words and threads
  int grid_threads = 2;
  std::vector<int> grid_depths = {1, 2};
  std::vector<int> grid_blocks = {1, 2, 4, 8};
  int reference_words = 20;  // words and threads of the headline ratios (libtorch, % of peak)
  int reference_threads = 2;
  int repeats = 11;      // timed calls per figure (median reported)
  int warmup = 2;        // untimed calls first
  int gemm_size = 2048;  // sgemm peak: C = A B, all gemm_size^2
  bool torch = true;     // time libtorch too when the build has it
  uint64_t seed = 1;     // random weights and inputs
  // startup
  std::string text = "The ball was huge!";  // the short sentence
  std::string emotion = "joy";
  std::string model;           // "" the default model (DefaultModelSpec), as `gesture predict`
  std::string gesture_binary;  // for the child-process figures; "" skips them
  int process_repeats = 5;
};

struct Section {
  std::string name;
  std::string help;  // what every figure of the section means (printed by `gesture bench --help`)
  std::function<nlohmann::json(const BenchParams&, std::ostream&)> run;
};

// Adds a section (a later one with the same name replaces it). Sections run in registration order.
void RegisterSection(Section section);
const std::vector<Section>& Sections();
// Registers "predictor" and "startup" (idempotent).
void RegisterBuiltinSections();

// Runs the named sections (empty: all) in registration order; prints a header with the machine (CPU model,
// cores, load average at start and end) and each section's table. Error "bench.section" for an unknown name.
nlohmann::json RunBench(const BenchParams& params, const std::vector<std::string>& only, std::ostream& out);

// Writes `bench` (RunBench's result) atomically, pretty-printed.
void WriteBenchJson(const nlohmann::json& bench, const std::string& path);

// Helpers shared by the sections.
double Median(std::vector<double> samples);
// Calls `f` warmup times, then `repeats` times timed (wall clock); returns the samples in ms.
std::vector<double> TimeCalls(const std::function<void()>& f, int warmup, int repeats);
// "1.23" with `digits` decimals.
std::string Fixed(double value, int digits);
// The 1-, 5- and 15-minute load averages (/proc/loadavg), or empty.
std::vector<double> LoadAverage();

}  // namespace gesture::bench
