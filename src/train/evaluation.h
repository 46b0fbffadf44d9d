// Scoring predictors on a dataset split the same way (docs/evaluation.md): a model directory or the lexical
// baseline through the predictor::Predictor interface, the majority class, and an external predictions file.
//
// Usage:
//   auto data = gesture::train::LoadBeat2Dataset(root);
//   auto predictor = gesture::predictor::LoadPredictor("models/predictor");
//   std::vector<gesture::train::EvalResult> rows = {
//       gesture::train::EvaluatePredictor(*predictor, data.test, "model"),
//       gesture::train::EvaluateMajority(data.train, data.test)};
//   std::cout << gesture::train::MarkdownTable(rows);
#pragma once

#include <iosfwd>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "predictor/predictor.h"
#include "train/beat2.h"
#include "train/metrics.h"

namespace gesture::train {

struct EvalResult {
  std::string name;
  ClassificationMetrics placement;
  RegressionMetrics intensity;
  // Shares of words placed by the predictor and by the labels: a predictor that gestures four times as often
  // as people do shows it here even when its F1 looks fine.
  double predicted_positive_rate() const;
  double label_positive_rate() const;
};

// Per-word truth and predictions, pooled over sentences.
struct WordScores {
  std::vector<int> truth_placement, predicted_placement;
  std::vector<double> truth_intensity, predicted_intensity;
  void Add(const Sentence& s, const std::vector<double>& intensity, const std::vector<int>& placement);
  EvalResult Score(std::string name) const;
};

// Predictor placement = its own placement (probability >= its stored threshold), or, with `threshold`,
// probability >= threshold; intensity = its intensity.
// Throws Error "eval.words" if the predictor returns a different number of words than a sentence has.
EvalResult EvaluatePredictor(predictor::Predictor& predictor, const std::vector<Sentence>& test, std::string name,
                             std::optional<double> threshold = std::nullopt);

// The training split's majority placement for every word, and its mean intensity.
EvalResult EvaluateMajority(const std::vector<Sentence>& train, const std::vector<Sentence>& test);

// External per-word intensities (docs/evaluation.md#external-predictions), placement = intensity > 0.5.
// Errors: "eval.predictions" (malformed, with the entry index), "eval.predictions_missing" (a test sentence
// without an entry, naming it), both naming the file.
EvalResult EvaluatePredictionsFile(const std::string& path, const std::vector<Sentence>& test, std::string name = "");

// The test sentences in the external-predictions format with every intensity null: a template to fill in.
nlohmann::json PredictionsTemplate(const std::vector<Sentence>& test);

// | name | acc | P | R | F1 (macro) | P | R | F1 (weighted) | P | R | F1 (positive) | predicted + | labels + |
// MAE | MSE | RMSE | R2 | r | rho |
std::string MarkdownTable(const std::vector<EvalResult>& rows);
nlohmann::json ToJson(const EvalResult& r);

// What `gesture eval` scores (docs/evaluation.md).
struct EvalParams {
  DatasetParams dataset;  // must be the split the model was trained with
  int max_sentences = 0;  // > 0: a deterministic sample of at most this many test sentences (SampleSentences)
  std::string model;      // model directory or "baseline"; "" = no model
  bool baselines = true;  // the majority class and the lexical baseline
  std::vector<std::string> predictions;  // external predictions files (EvaluatePredictionsFile)
};

// Every k-th sentence, k = size / max_sentences, at most max_sentences: a deterministic sample spread over all
// recordings. All of them when max_sentences <= 0 or there are not more.
std::vector<Sentence> SampleSentences(const std::vector<Sentence>& sentences, int max_sentences);

// LoadBeat2Dataset(root, params.dataset) with the test split sampled to params.max_sentences (test_stats then
// counts the sample).
Beat2Dataset LoadEvalDataset(const std::string& root, const EvalParams& params);

// `predictor` at its own (stored, calibrated) threshold and, when that is not 0.5, at 0.5 as well, so
// calibration's effect is visible: rows "<name> @ 0.37 (stored)" and "<name> @ 0.5", or one row "<name>".
std::vector<EvalResult> EvaluateAtStoredThreshold(predictor::Predictor& predictor, const std::vector<Sentence>& test);

// The rows of `gesture eval`, in order: the model (EvaluateAtStoredThreshold; an untrained one gets a warning on
// `log`), the majority and lexical baselines, each predictions file. Error "eval.data" when the test split is
// empty, and those of LoadPredictor and the scoring functions above.
std::vector<EvalResult> Evaluate(const Beat2Dataset& data, const EvalParams& params, std::ostream& log);

// {"data": root, "test": {recordings, sentences, words, positive_words}, "results": [ToJson(row)...]}.
nlohmann::json EvalReportToJson(const Beat2Dataset& data, const std::vector<EvalResult>& rows);

}  // namespace gesture::train
