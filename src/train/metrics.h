// Placement (binary classification) and intensity (regression) metrics, with every edge case defined
// (docs/evaluation.md#metrics).
//
// Usage:
//   auto c = gesture::train::ClassificationMetrics::Compute(truth, predicted);   // vectors of 0/1
//   c.accuracy; c.macro.f1; c.weighted.precision; c.positive.recall;
//   auto r = gesture::train::RegressionMetrics::Compute(truth_intensity, predicted_intensity);
//
// Conventions (sklearn's zero_division=0 where a ratio is 0/0):
//  - precision of a class nobody predicted = 0; recall of a class absent from the truth = 0; F1 = 0 when P+R=0.
//  - macro = unweighted mean over the two classes {0, 1}, always both (so all-one-class truth gives macro
//    values that count the absent class as 0); weighted = mean weighted by each class's support in the truth.
//  - Pearson/Spearman = 0 when either side has zero variance (undefined correlation; reported, not NaN).
//  - R2 = 1 - SS_res/SS_tot; when SS_tot = 0 (constant truth): 1 if SS_res = 0, else 0.
//  - Spearman = Pearson of average ranks (ties share the mean of their ranks).
//  - empty input: every metric 0, count 0.
#pragma once

#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace gesture::train {

struct PrecisionRecallF1 {
  double precision = 0.0, recall = 0.0, f1 = 0.0;
};

struct ClassificationMetrics {
  long count = 0;
  long true_positive = 0, false_positive = 0, true_negative = 0, false_negative = 0;
  double accuracy = 0.0;
  PrecisionRecallF1 positive, negative, macro, weighted;
  static ClassificationMetrics Compute(const std::vector<int>& truth, const std::vector<int>& predicted);
};

struct RegressionMetrics {
  long count = 0;
  double mae = 0.0, mse = 0.0, rmse = 0.0, r2 = 0.0, pearson = 0.0, spearman = 0.0;
  static RegressionMetrics Compute(const std::vector<double>& truth, const std::vector<double>& predicted);
};

// The placement threshold t (placement = probability >= t) that maximises positive-class F1 on a validation
// split: every midpoint between consecutive distinct probabilities is a candidate (plus one above the largest).
// Ties go to the higher threshold (fewer predicted positives). No positive in `truth`, or no words: 0.5, the
// uncalibrated default. Throws Error "metrics.size" when the sizes differ.
struct ThresholdChoice {
  double threshold = 0.5;
  double f1 = 0.0;              // positive F1 at `threshold`
  double f1_at_half = 0.0;      // positive F1 at 0.5, for comparison
  double predicted_rate = 0.0;  // share of words predicted positive at `threshold`
  double label_rate = 0.0;      // share of words positive in `truth`
};
ThresholdChoice ChoosePlacementThreshold(const std::vector<double>& probability, const std::vector<int>& truth);

// 1-based average ranks (ties get the mean of the ranks they span).
std::vector<double> AverageRanks(const std::vector<double>& values);
double Pearson(const std::vector<double>& x, const std::vector<double>& y);

nlohmann::json ToJson(const ClassificationMetrics& m);
nlohmann::json ToJson(const RegressionMetrics& m);

}  // namespace gesture::train
