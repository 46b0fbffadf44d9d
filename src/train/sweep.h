// The paper's Table I sweep (docs/evaluation.md, "Sweep"): one model trained and scored per configuration of a
// grid of depths x self-attention blocks on one BEAT2-format dataset, with its GFLOPs per word and the Eigen
// engine's one-thread latency, written as OUT/depth<D>_sa<S>/ model directories, OUT/sweep.json and OUT/sweep.md.
// GL-free and torch-free: the training step is a parameter (train::TrainModel in a libtorch build; tests pass
// their own), so the grid, scoring, timing and tables build and run everywhere.
//
//   gesture::train::SweepParams params;
//   params.data = "corpus";  params.output_dir = "sweep";  params.depths = {1};
//   const auto result = gesture::train::RunSweep(params, &gesture::train::TrainModel, std::cerr);
//   std::cout << result.Markdown();
#pragma once

#include <functional>
#include <iosfwd>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "predictor/config.h"
#include "predictor/perceiver.h"
#include "train/beat2.h"
#include "train/evaluation.h"
#include "train/features.h"
#include "train/trainer.h"

namespace gesture::train {

// Trains `config` on `train` into the model directory `out_dir` (the signature of train::TrainModel).
using TrainFunction =
    std::function<TrainReport(const std::vector<Sentence>& train, predictor::ModelConfig config,
                              const FeatureExtractor& features, const std::string& out_dir, const TrainParams& params)>;

struct SweepParams {
  std::string data;        // BEAT2 root (textgrid/ + sem/)
  std::string output_dir;  // output_dir/depth<D>_sa<S>/ per configuration, output_dir/sweep.json, sweep.md
  std::string config;      // base config.json; "" = the paper's selected configuration
  std::vector<int> depths = {1, 2};
  std::vector<int> self_blocks = {1, 2, 4, 8};
  DatasetParams dataset;              // its sentence cut goes into every config.json (SentenceSplitOf)
  TrainParams train = {.epochs = 5};  // the same for every configuration; positive_classes from `dataset`
  int latency_words = 20;             // words per sentence of the GFLOPs and latency columns
  int latency_runs = 20;              // timed engine runs per configuration (the median is reported)
};

struct SweepRow {
  int depth = 0, self_blocks = 0;
  std::string model_dir;
  double gflops_per_word = 0.0;
  double latency_ms = 0.0;  // median one-thread Forward of one latency_words sentence
  TrainReport train;
  EvalResult eval;  // on the test split
};

struct SweepResult {
  int latency_words = 20;
  std::vector<SweepRow> rows;     // depths x self_blocks, in that order
  std::string Markdown() const;   // sweep.md: header and one line per row
  nlohmann::json ToJson() const;  // sweep.json: one object per row
};

// Runs the grid: loads the dataset (its issues go to `log` as warnings), then per configuration trains it with
// `train_model`, scores it on the test split, counts its GFLOPs and times it, and writes `log` a line before and
// after. Writes output_dir/sweep.json and sweep.md atomically at the end. Errors: those of LoadBeat2Dataset,
// LoadModelConfig, `train_model`, LoadPredictor and EvaluatePredictor.
SweepResult RunSweep(const SweepParams& params, const TrainFunction& train_model, std::ostream& log);

// Median wall milliseconds of Forward for one sentence of `words` words over `runs` timed runs after one warm-up,
// on the calling thread's compute-thread setting (predictor::SetComputeThreads: the sweep's table says 1 thread).
double EngineLatencyMs(const predictor::PerceiverModel& model, int words, int runs);

// One line of sweep.md (with its newline).
std::string SweepMarkdownLine(const SweepRow& row);

}  // namespace gesture::train
