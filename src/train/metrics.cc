#include "train/metrics.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>

#include "core/error.h"

namespace gesture::train {
namespace {

double Ratio(double a, double b) { return b == 0.0 ? 0.0 : a / b; }

PrecisionRecallF1 Prf(double tp, double fp, double fn) {
  PrecisionRecallF1 r;
  r.precision = Ratio(tp, tp + fp);
  r.recall = Ratio(tp, tp + fn);
  r.f1 = Ratio(2.0 * r.precision * r.recall, r.precision + r.recall);
  return r;
}

}  // namespace

ClassificationMetrics ClassificationMetrics::Compute(const std::vector<int>& truth, const std::vector<int>& predicted) {
  if (truth.size() != predicted.size())
    throw Error("metrics.size", "truth has " + std::to_string(truth.size()) + " labels, predictions " +
                                    std::to_string(predicted.size()));
  ClassificationMetrics m;
  m.count = static_cast<long>(truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    const bool t = truth[i] != 0, p = predicted[i] != 0;
    if (t && p) ++m.true_positive;
    else if (!t && p) ++m.false_positive;
    else if (!t && !p) ++m.true_negative;
    else ++m.false_negative;
  }
  if (m.count == 0) return m;
  const double tp = static_cast<double>(m.true_positive), fp = static_cast<double>(m.false_positive);
  const double tn = static_cast<double>(m.true_negative), fn = static_cast<double>(m.false_negative);
  m.accuracy = (tp + tn) / static_cast<double>(m.count);
  m.positive = Prf(tp, fp, fn);
  m.negative = Prf(tn, fn, fp);
  m.macro = {(m.positive.precision + m.negative.precision) / 2.0, (m.positive.recall + m.negative.recall) / 2.0,
             (m.positive.f1 + m.negative.f1) / 2.0};
  const double wp = (tp + fn) / static_cast<double>(m.count), wn = 1.0 - wp;
  m.weighted = {wp * m.positive.precision + wn * m.negative.precision, wp * m.positive.recall + wn * m.negative.recall,
                wp * m.positive.f1 + wn * m.negative.f1};
  return m;
}

ThresholdChoice ChoosePlacementThreshold(const std::vector<double>& probability, const std::vector<int>& truth) {
  if (probability.size() != truth.size())
    throw Error("metrics.size", "truth has " + std::to_string(truth.size()) + " labels, probabilities " +
                                    std::to_string(probability.size()));
  ThresholdChoice best;
  const size_t n = truth.size();
  if (n == 0) return best;
  const long positives = std::count_if(truth.begin(), truth.end(), [](int t) { return t != 0; });
  auto f1_of = [&](long tp, long fp) {
    return Prf(static_cast<double>(tp), static_cast<double>(fp), static_cast<double>(positives - tp)).f1;
  };
  // One sorted sweep from the highest probability down: lowering the threshold past a group of equal
  // probabilities turns that whole group positive. The counts at 0.5 are read off the same sweep.
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return probability[a] > probability[b]; });
  long tp = 0, fp = 0, tp_half = 0, fp_half = 0, best_predicted = 0;
  double best_f1 = -1.0, best_t = 0.5;
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && probability[order[j]] == probability[order[i]]) {
      (truth[order[j]] != 0 ? tp : fp)++;
      ++j;
    }
    const double here = probability[order[i]];
    if (here >= 0.5) tp_half = tp, fp_half = fp;
    // threshold between this group and the next lower probability (or just below this group at the end)
    const double t = j < n ? (here + probability[order[j]]) / 2.0 : here;
    const double f1 = f1_of(tp, fp);
    if (f1 > best_f1) {  // strict: on ties the earlier (higher) threshold stays
      best_f1 = f1;
      best_t = t;
      best_predicted = tp + fp;
    }
    i = j;
  }
  const double words = static_cast<double>(n);
  best.label_rate = static_cast<double>(positives) / words;
  best.f1_at_half = f1_of(tp_half, fp_half);
  if (positives == 0) {  // no threshold is better than another: keep 0.5
    best.f1 = best.f1_at_half;
    best.predicted_rate = static_cast<double>(tp_half + fp_half) / words;
    return best;
  }
  best.threshold = best_t;
  best.f1 = best_f1;
  best.predicted_rate = static_cast<double>(best_predicted) / words;
  return best;
}

std::vector<double> AverageRanks(const std::vector<double>& values) {
  std::vector<size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    const double rank = (static_cast<double>(i) + static_cast<double>(j)) / 2.0 + 1.0;
    for (size_t k = i; k <= j; ++k) ranks[order[k]] = rank;
    i = j + 1;
  }
  return ranks;
}

double Pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  if (n == 0) return 0.0;
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(n);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0.0 || syy <= 0.0) return 0.0;
  return sxy / std::sqrt(sxx * syy);
}

RegressionMetrics RegressionMetrics::Compute(const std::vector<double>& truth, const std::vector<double>& predicted) {
  if (truth.size() != predicted.size())
    throw Error("metrics.size", "truth has " + std::to_string(truth.size()) + " values, predictions " +
                                    std::to_string(predicted.size()));
  RegressionMetrics m;
  m.count = static_cast<long>(truth.size());
  if (m.count == 0) return m;
  const double n = static_cast<double>(m.count);
  const double mean = std::accumulate(truth.begin(), truth.end(), 0.0) / n;
  double abs_sum = 0.0, sq_sum = 0.0, tot = 0.0;
  for (size_t i = 0; i < truth.size(); ++i) {
    const double e = predicted[i] - truth[i];
    abs_sum += std::abs(e);
    sq_sum += e * e;
    tot += (truth[i] - mean) * (truth[i] - mean);
  }
  m.mae = abs_sum / n;
  m.mse = sq_sum / n;
  m.rmse = std::sqrt(m.mse);
  m.r2 = tot > 0.0 ? 1.0 - sq_sum / tot : (sq_sum == 0.0 ? 1.0 : 0.0);
  m.pearson = Pearson(truth, predicted);
  m.spearman = Pearson(AverageRanks(truth), AverageRanks(predicted));
  return m;
}

nlohmann::json ToJson(const ClassificationMetrics& m) {
  auto prf = [](const PrecisionRecallF1& p) {
    return nlohmann::json{{"precision", p.precision}, {"recall", p.recall}, {"f1", p.f1}};
  };
  return {{"count", m.count},
          {"accuracy", m.accuracy},
          {"confusion",
           {{"tp", m.true_positive}, {"fp", m.false_positive}, {"tn", m.true_negative}, {"fn", m.false_negative}}},
          {"positive", prf(m.positive)},
          {"negative", prf(m.negative)},
          {"macro", prf(m.macro)},
          {"weighted", prf(m.weighted)}};
}

nlohmann::json ToJson(const RegressionMetrics& m) {
  return {{"count", m.count}, {"mae", m.mae},         {"mse", m.mse},          {"rmse", m.rmse},
          {"r2", m.r2},       {"pearson", m.pearson}, {"spearman", m.spearman}};
}

}  // namespace gesture::train
