#include "train/sweep.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>

#include "core/error.h"
#include "core/file_util.h"
#include "predictor/model_io.h"
#include "predictor/predictor.h"

namespace gesture::train {

double EngineLatencyMs(const predictor::PerceiverModel& model, int words, int runs) {
  if (words < 1 || runs < 1) {
    throw Error(
        "sweep.params",
        "latency needs at least 1 word and 1 run, got " + std::to_string(words) + " and " + std::to_string(runs),
        {.field = words < 1 ? "latency_words" : "latency_runs"});
  }
  const auto& a = model.config();
  predictor::PerceiverState state(model);
  std::vector<float> sentence(static_cast<size_t>(a.sentence_dim), 0.01f),
      inputs(static_cast<size_t>(words * a.word_dim), 0.02f);
  std::vector<float> p(static_cast<size_t>(words)), i(static_cast<size_t>(words));
  std::vector<double> times;
  for (int r = 0; r < runs + 1; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    predictor::Forward(model, state, sentence, inputs.data(), words, p, i);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (r > 0) times.push_back(ms);  // first run warms caches
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

std::string SweepMarkdownLine(const SweepRow& row) {
  const auto& p = row.eval.placement;
  char line[400];
  std::snprintf(line, sizeof line, "| %d | %d | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.3f | %.2f | %.0f | %zu |\n",
                row.depth, row.self_blocks, 100 * p.accuracy, 100 * p.macro.precision, 100 * p.macro.f1,
                100 * p.weighted.precision, 100 * p.weighted.f1, 100 * p.positive.f1, row.gflops_per_word,
                row.latency_ms, row.train.words_per_second, row.train.history.size());
  return line;
}

std::string SweepResult::Markdown() const {
  std::string table =
      "| depth | SA | acc | prec (macro) | F1 (macro) | prec (weighted) | F1 (weighted) | pos F1 | GFLOPs/word | "
      "latency ms (" +
      std::to_string(latency_words) +
      " words, 1 thread) | train words/s | epochs |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SweepRow& row : rows) table += SweepMarkdownLine(row);
  return table;
}

nlohmann::json SweepResult::ToJson() const {
  nlohmann::json out = nlohmann::json::array();
  for (const SweepRow& row : rows) {
    out.push_back({{"depth", row.depth},
                   {"self_blocks", row.self_blocks},
                   {"model", row.model_dir},
                   {"gflops_per_word", row.gflops_per_word},
                   {"latency_ms", row.latency_ms},
                   {"latency_words", latency_words},
                   {"train", row.train.ToJson()},
                   {"eval", train::ToJson(row.eval)}});
  }
  return out;
}

SweepResult RunSweep(const SweepParams& params, const TrainFunction& train_model, std::ostream& log) {
  predictor::ModelConfig base;
  if (!params.config.empty()) base = predictor::LoadModelConfig(params.config);
  const auto data = LoadBeat2Dataset(params.data, params.dataset);
  for (const auto& issue : data.issues) log << "warning: " << issue.Format() << "\n";
  const FeatureExtractor features(base, "");
  TrainParams train_params = params.train;
  train_params.positive_classes = PositiveClassesName(params.dataset.positive_classes);
  SweepResult result;
  result.latency_words = params.latency_words;
  for (int depth : params.depths) {
    for (int sa : params.self_blocks) {
      predictor::ModelConfig config = base;
      config.architecture.depth = depth;
      config.architecture.self_blocks_per_depth = sa;
      config.description = "gesture sweep: depth " + std::to_string(depth) + ", SA " + std::to_string(sa) + " on " +
                           params.data;
      config.sentences = SentenceSplitOf(params.dataset.sentences);
      SweepRow row;
      row.depth = depth;
      row.self_blocks = sa;
      row.model_dir = params.output_dir + "/depth" + std::to_string(depth) + "_sa" + std::to_string(sa);
      log << "== depth " << depth << ", SA " << sa << " -> " << row.model_dir << "\n";
      row.train = train_model(data.train, config, features, row.model_dir, train_params);
      auto predictor = predictor::LoadPredictor(row.model_dir);
      row.eval = EvaluatePredictor(*predictor, data.test, row.model_dir);
      const auto loaded = predictor::LoadModelDirectory(row.model_dir);
      row.gflops_per_word = predictor::CountFlops(config.architecture, params.latency_words).model / 1e9;
      row.latency_ms = EngineLatencyMs(*loaded.model, params.latency_words, params.latency_runs);
      log << SweepMarkdownLine(row);
      result.rows.push_back(std::move(row));
    }
  }
  WriteFileAtomic(params.output_dir + "/sweep.json", result.ToJson().dump(2) + "\n");
  WriteFileAtomic(params.output_dir + "/sweep.md", result.Markdown());
  return result;
}

}  // namespace gesture::train
