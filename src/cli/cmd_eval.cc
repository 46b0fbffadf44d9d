// gesture eval: score a model and the baselines on the test split of BEAT2-format data (docs/evaluation.md).
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/number_option.h"
#include "cli/positive_classes_option.h"
#include "core/error.h"
#include "core/file_util.h"
#include "predictor/lexical_baseline.h"
#include "predictor/predictor.h"
#include "train/beat2.h"
#include "train/evaluation.h"

namespace {

struct EvalOptions {
  std::string data, model, write_template, positive_classes = "iconic+metaphoric";
  std::vector<std::string> predictions;
  int train_percent = 80;
  int max_sentences = 0;
  double pause = 0.2;
  bool speaker_disjoint = false, json = false, no_baselines = false;
};

void RunEval(const EvalOptions& o) {
  using namespace gesture;
  train::DatasetParams dp;
  dp.sentences.pause_s = o.pause;
  dp.split.train_percent = o.train_percent;
  dp.split.speaker_disjoint = o.speaker_disjoint;
  dp.positive_classes = train::ParsePositiveClasses(o.positive_classes);
  auto data = train::LoadBeat2Dataset(o.data, dp);
  if (o.max_sentences > 0 && static_cast<int>(data.test.size()) > o.max_sentences) {
    // every k-th test sentence: a deterministic sample spread over all test recordings
    std::vector<train::Sentence> sample;
    const size_t step = data.test.size() / static_cast<size_t>(o.max_sentences);
    for (size_t i = 0; i < data.test.size() && static_cast<int>(sample.size()) < o.max_sentences; i += step)
      sample.push_back(data.test[i]);
    data.test = std::move(sample);
    data.test_stats = train::ComputeStats(data.test);
  }
  for (const auto& issue : data.issues) std::cerr << "warning: " << issue.Format() << "\n";
  if (!o.write_template.empty()) {
    WriteFileAtomic(o.write_template, train::PredictionsTemplate(data.test).dump(1) + "\n");
    std::cerr << "wrote " << o.write_template << " (" << data.test.size() << " test sentences)\n";
    if (o.model.empty() && o.predictions.empty()) return;
  }
  if (data.test.empty()) throw Error("eval.data", "the test split of " + o.data + " is empty", {.file = o.data});
  std::vector<train::EvalResult> rows;
  if (!o.model.empty()) {
    auto predictor = predictor::LoadPredictor(o.model);
    if (!predictor->meaningful()) std::cerr << "warning: " << predictor->name() << " is an UNTRAINED model\n";
    // At its stored (calibrated) threshold, and at 0.5 when that differs, so calibration's effect is visible.
    const auto threshold = predictor->placement_threshold();
    if (threshold && *threshold != 0.5) {
      char label[64];
      std::snprintf(label, sizeof label, " @ %.3g (stored)", *threshold);
      rows.push_back(train::EvaluatePredictor(*predictor, data.test, predictor->name() + label));
      rows.push_back(train::EvaluatePredictor(*predictor, data.test, predictor->name() + " @ 0.5", 0.5));
    } else {
      rows.push_back(train::EvaluatePredictor(*predictor, data.test, predictor->name()));
    }
  }
  if (!o.no_baselines) {
    rows.push_back(train::EvaluateMajority(data.train, data.test));
    auto lexical = predictor::MakeLexicalBaseline();
    rows.push_back(train::EvaluatePredictor(*lexical, data.test, "lexical baseline"));
  }
  for (const auto& path : o.predictions) rows.push_back(train::EvaluatePredictionsFile(path, data.test));
  if (o.json) {
    nlohmann::json out = {{"data", o.data},
                          {"test", {{"recordings", data.test_stats.recordings},
                                    {"sentences", data.test_stats.sentences},
                                    {"words", data.test_stats.words},
                                    {"positive_words", data.test_stats.positive_words}}},
                          {"results", nlohmann::json::array()}};
    for (const auto& r : rows) out["results"].push_back(train::ToJson(r));
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::cout << "Test split of " << o.data << ": " << data.test_stats.recordings << " recordings, "
            << data.test_stats.sentences << " sentences, " << data.test_stats.words << " words ("
            << data.test_stats.positive_words << " positive, " << o.positive_classes
            << "). Placement in %, intensity raw; predicted + / labels + = share of words placed.\n\n"
            << train::MarkdownTable(rows);
}

void RegisterEval(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  auto* cmd = app.add_subcommand("eval", "Score a model, the majority class, the lexical baseline and external "
                                         "predictions on the test split of BEAT2-format data");
  cmd->add_option("--data", o->data, "BEAT2 root holding textgrid/ and sem/")->required();
  cmd->add_option("--model", o->model, "model directory (or 'baseline'); omit to score only the baselines");
  cmd->add_option("--predictions", o->predictions, "external per-word intensities (JSON, docs/evaluation.md), "
                                                   "binarized at 0.5; repeatable");
  cmd->add_option("--write-template", o->write_template, "write the test sentences as a predictions template");
  gesture::cli::AddNumber(*cmd, "--train-percent", o->train_percent, "train share of the split (default 80, as training)",
                          {1, 99});
  gesture::cli::AddPositiveClassesOption(*cmd, o->positive_classes, "use what the model was trained with");
  cmd->add_flag("--speaker-disjoint", o->speaker_disjoint, "split by speaker (use what the model was trained with)");
  gesture::cli::AddNumber(*cmd, "--pause", o->pause, "pause in seconds that ends a sentence (default 0.2)", {0, 10});
  gesture::cli::AddNumber(*cmd, "--max-sentences", o->max_sentences, "score a deterministic sample of N test sentences (every "
                                                     "k-th), for slow models on a small machine",
                          {1, 10000000});
  cmd->add_flag("--no-baselines", o->no_baselines, "leave out the majority and lexical baselines");
  cmd->add_flag("--json", o->json, "JSON instead of a markdown table");
  cmd->callback([o] { RunEval(*o); });
}

}  // namespace

static const gesture::cli::Registrar kRegistrar("eval", &RegisterEval);
