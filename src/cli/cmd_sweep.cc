// gesture sweep: train and evaluate the paper's Table I grid (depth x self-attention blocks) on BEAT2-format data.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/command.h"
#include "cli/number_option.h"
#include "core/error.h"
#include "core/file_util.h"
#include "predictor/model_io.h"
#include "predictor/predictor.h"
#include "train/beat2.h"
#include "train/evaluation.h"
#include "train/trainer.h"

namespace {

struct SweepOptions {
  std::string data, output, config;
  std::string depths = "1,2", self_blocks = "1,2,4,8";
  int epochs = 5, threads = 0, latency_words = 20, latency_runs = 20;
  long max_words_per_epoch = 0;
  uint64_t seed = 1;
  double learning_rate = 5e-4;
  bool speaker_disjoint = false, json = false;
};

// Median single-thread latency (ms) of the Eigen engine for one sentence of `words` words.
[[maybe_unused]] double EngineLatencyMs(const gesture::predictor::PerceiverModel& model, int words, int runs) {
  using namespace gesture::predictor;
  const auto& a = model.config();
  PerceiverState state(model);
  std::vector<float> sentence(static_cast<size_t>(a.sentence_dim), 0.01f), inputs(static_cast<size_t>(words * a.word_dim), 0.02f);
  std::vector<float> p(static_cast<size_t>(words)), i(static_cast<size_t>(words));
  std::vector<double> times;
  for (int r = 0; r < runs + 1; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    Forward(model, state, sentence, inputs.data(), words, p, i);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (r > 0) times.push_back(ms);  // first run warms caches
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

void RunSweep(const SweepOptions& o) {
  using namespace gesture;
  if (!train::kTrainerAvailable)
    throw Error("train.unavailable", "gesture sweep trains models: build with -DGESTURE_WITH_TORCH=ON (docs/training.md)");
#ifndef GESTURE_HAVE_TORCH
  (void)o;
#else
  predictor::ModelConfig base;
  if (!o.config.empty()) base = predictor::LoadModelConfig(o.config);
  train::DatasetParams dp;
  dp.split.speaker_disjoint = o.speaker_disjoint;
  const auto data = train::LoadBeat2Dataset(o.data, dp);
  for (const auto& issue : data.issues) std::cerr << "warning: " << issue.Format() << "\n";
  const train::FeatureExtractor features(base, "");
  nlohmann::json rows = nlohmann::json::array();
  std::string table =
      "| depth | SA | acc | prec (macro) | F1 (macro) | prec (weighted) | F1 (weighted) | pos F1 | GFLOPs/word | "
      "latency ms (" + std::to_string(o.latency_words) + " words, 1 thread) | train words/s | epochs |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  Eigen::setNbThreads(1);
  for (int depth : gesture::cli::ParseIntegerList(o.depths, "--depths", {1, 1024})) {
    for (int sa : gesture::cli::ParseIntegerList(o.self_blocks, "--self-blocks", {0, 1024})) {
      predictor::ModelConfig config = base;
      config.architecture.depth = depth;
      config.architecture.self_blocks_per_depth = sa;
      config.description = "gesture sweep: depth " + std::to_string(depth) + ", SA " + std::to_string(sa) + " on " + o.data;
      const std::string dir = o.output + "/depth" + std::to_string(depth) + "_sa" + std::to_string(sa);
      std::cerr << "== depth " << depth << ", SA " << sa << " -> " << dir << "\n";
      train::TrainParams tp;
      tp.epochs = o.epochs;
      tp.seed = o.seed;
      tp.learning_rate = o.learning_rate;
      tp.threads = o.threads;
      tp.max_words_per_epoch = o.max_words_per_epoch;
      const auto report = train::TrainModel(data.train, config, features, dir, tp);
      auto predictor = predictor::LoadPredictor(dir);
      const auto result = train::EvaluatePredictor(*predictor, data.test, dir);
      const auto loaded = predictor::LoadModelDirectory(dir);
      const double gflops = predictor::CountFlops(config.architecture, o.latency_words).model / 1e9;
      const double latency = EngineLatencyMs(*loaded.model, o.latency_words, o.latency_runs);
      const auto& p = result.placement;
      char line[400];
      std::snprintf(line, sizeof line, "| %d | %d | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.3f | %.2f | %.0f | %zu |\n",
                    depth, sa, 100 * p.accuracy, 100 * p.macro.precision, 100 * p.macro.f1, 100 * p.weighted.precision,
                    100 * p.weighted.f1, 100 * p.positive.f1, gflops, latency, report.words_per_second,
                    report.history.size());
      table += line;
      rows.push_back({{"depth", depth},
                      {"self_blocks", sa},
                      {"model", dir},
                      {"gflops_per_word", gflops},
                      {"latency_ms", latency},
                      {"latency_words", o.latency_words},
                      {"train", report.ToJson()},
                      {"eval", train::ToJson(result)}});
      std::cerr << line;
    }
  }
  WriteFileAtomic(o.output + "/sweep.json", rows.dump(2) + "\n");
  WriteFileAtomic(o.output + "/sweep.md", table);
  if (o.json) std::cout << rows.dump(2) << "\n";
  else std::cout << table;
#endif
}

void RegisterSweep(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  auto* cmd = app.add_subcommand("sweep", "Train and evaluate the Table I grid (depth x self-attention blocks): "
                                          "accuracy, precision, F1, GFLOPs and latency per configuration");
  cmd->add_option("--data", o->data, "BEAT2 root holding textgrid/ and sem/")->required();
  cmd->add_option("-o,--output", o->output, "folder for the models and sweep.md / sweep.json")->required();
  cmd->add_option("--config", o->config, "base model config.json (default: the paper's selected configuration)");
  cmd->add_option("--depths", o->depths, "comma-separated depths (default 1,2)");
  cmd->add_option("--self-blocks", o->self_blocks, "comma-separated self-attention blocks (default 1,2,4,8)");
  gesture::cli::AddNumber(*cmd, "--epochs", o->epochs, "maximum epochs per configuration (default 5)", {1, 100000});
  gesture::cli::AddNumber(*cmd, "--max-words-per-epoch", o->max_words_per_epoch, "cap on training words per epoch", {0, 1e12});
  gesture::cli::AddNumber(*cmd, "--seed", o->seed, "training seed (default 1)", {0, 9007199254740992.0});
  gesture::cli::AddNumber(*cmd, "--lr", o->learning_rate, "AdamW peak learning rate (default 5e-4)", {1e-12, 10});
  gesture::cli::AddNumber(*cmd, "--threads", o->threads, "torch threads for training (default: all cores)", {0, 1024});
  gesture::cli::AddNumber(*cmd, "--latency-words", o->latency_words, "words per sentence for GFLOPs and latency (default 20)", {1, 10000});
  gesture::cli::AddNumber(*cmd, "--latency-runs", o->latency_runs, "timed engine runs per configuration (median; default 20)", {1, 100000});
  cmd->add_flag("--speaker-disjoint", o->speaker_disjoint, "split by speaker instead of by recording");
  cmd->add_flag("--json", o->json, "JSON instead of a markdown table");
  cmd->callback([o] { RunSweep(*o); });
}

}  // namespace

static const gesture::cli::Registrar kRegistrar("sweep", &RegisterSweep);
