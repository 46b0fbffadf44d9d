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

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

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

}  // namespace gesture::train
