// gesture eval: score a model and the baselines on the test split of BEAT2-format data (docs/evaluation.md);
// the scoring is train::LoadEvalDataset + train::Evaluate (src/train/evaluation.h).
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/dataset_options.h"
#include "cli/number_option.h"
#include "core/file_util.h"
#include "train/evaluation.h"

namespace gesture::cli {
namespace {

struct EvalOptions {
  std::string data, model, write_template;
  std::vector<std::string> predictions;
  DatasetOptions dataset;
  int max_sentences = 0;
  bool json = false, no_baselines = false;
};

void RunEval(const EvalOptions& o) {
  train::EvalParams params;
  params.dataset = o.dataset.ToParams();
  params.max_sentences = o.max_sentences;
  params.model = o.model;
  params.baselines = !o.no_baselines;
  params.predictions = o.predictions;
  const train::Beat2Dataset data = train::LoadEvalDataset(o.data, params);
  for (const auto& issue : data.issues) std::cerr << "warning: " << issue.Format() << "\n";
  if (!o.write_template.empty()) {
    WriteFileAtomic(o.write_template, train::PredictionsTemplate(data.test).dump(1) + "\n");
    std::cerr << "wrote " << o.write_template << " (" << data.test.size() << " test sentences)\n";
    if (o.model.empty() && o.predictions.empty()) return;
  }
  const std::vector<train::EvalResult> rows = train::Evaluate(data, params, std::cerr);
  if (o.json) {
    std::cout << train::EvalReportToJson(data, rows).dump(2) << "\n";
    return;
  }
  std::cout << "Test split of " << o.data << ": " << data.test_stats.recordings << " recordings, "
            << data.test_stats.sentences << " sentences, " << data.test_stats.words << " words ("
            << data.test_stats.positive_words << " positive, " << o.dataset.positive_classes
            << "). Placement in %, intensity raw; predicted + / labels + = share of words placed.\n\n"
            << train::MarkdownTable(rows);
}

void AddEvalOptions(CLI::App& command, EvalOptions& o) {
  command.description(
      "Score a model, the majority class, the lexical baseline and external predictions on the test "
      "split of BEAT2-format data");
  command.add_option("--data", o.data, "BEAT2 root holding textgrid/ and sem/")->required();
  command.add_option("--model", o.model, "model directory (or 'baseline'); omit to score only the baselines");
  command.add_option("--predictions", o.predictions,
                     "external per-word intensities (JSON, docs/evaluation.md), binarized at 0.5; repeatable");
  command.add_option("--write-template", o.write_template, "write the test sentences as a predictions template");
  o.dataset.AddTo(command, {.positive_classes = "use what the model was trained with",
                            .split = "use what the model was trained with"});
  AddNumber(command, "--max-sentences", o.max_sentences,
            "score a deterministic sample of N test sentences (every k-th), for slow models on a "
            "small machine",
            {1, 10000000});
  command.add_flag("--no-baselines", o.no_baselines, "leave out the majority and lexical baselines");
  command.add_flag("--json", o.json, "JSON instead of a markdown table");
}

const Registrar kRegistrar("eval", "score a model and the baselines on the test split of BEAT2-format data",
                           &AddEvalOptions, &RunEval);

}  // namespace
}  // namespace gesture::cli
