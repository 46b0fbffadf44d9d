#include "train/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace gesture::train {
namespace {

// Hand-computed: tp 1, fn 2, fp 1, tn 4.
TEST(ClassificationMetricsTest, HandComputedImbalancedCase) {
  const auto m = ClassificationMetrics::Compute({1, 1, 1, 0, 0, 0, 0, 0}, {1, 0, 0, 1, 0, 0, 0, 0});
  EXPECT_EQ(m.true_positive, 1);
  EXPECT_EQ(m.false_negative, 2);
  EXPECT_EQ(m.false_positive, 1);
  EXPECT_EQ(m.true_negative, 4);
  EXPECT_DOUBLE_EQ(m.accuracy, 5.0 / 8.0);
  EXPECT_DOUBLE_EQ(m.positive.precision, 0.5);
  EXPECT_DOUBLE_EQ(m.positive.recall, 1.0 / 3.0);
  EXPECT_NEAR(m.positive.f1, 0.4, 1e-12);
  EXPECT_NEAR(m.negative.precision, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.negative.recall, 0.8, 1e-12);
  EXPECT_NEAR(m.negative.f1, 8.0 / 11.0, 1e-12);
  EXPECT_NEAR(m.macro.precision, 7.0 / 12.0, 1e-12);
  EXPECT_NEAR(m.macro.recall, 17.0 / 30.0, 1e-12);
  EXPECT_NEAR(m.macro.f1, (0.4 + 8.0 / 11.0) / 2.0, 1e-12);
  EXPECT_NEAR(m.weighted.precision, 3.0 / 8.0 * 0.5 + 5.0 / 8.0 * 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.weighted.recall, m.accuracy, 1e-12);  // support-weighted recall is always accuracy
  EXPECT_NEAR(m.weighted.f1, 3.0 / 8.0 * 0.4 + 5.0 / 8.0 * 8.0 / 11.0, 1e-12);
}

TEST(ClassificationMetricsTest, AllOneClassTruthAndPrediction) {
  // all negative, predicted all negative: the positive class has no support and no predictions -> 0
  const auto m = ClassificationMetrics::Compute({0, 0, 0}, {0, 0, 0});
  EXPECT_DOUBLE_EQ(m.accuracy, 1.0);
  EXPECT_DOUBLE_EQ(m.positive.precision, 0.0);
  EXPECT_DOUBLE_EQ(m.positive.recall, 0.0);
  EXPECT_DOUBLE_EQ(m.positive.f1, 0.0);
  EXPECT_DOUBLE_EQ(m.negative.f1, 1.0);
  EXPECT_DOUBLE_EQ(m.macro.f1, 0.5);
  EXPECT_DOUBLE_EQ(m.weighted.f1, 1.0);
  // all positive truth, predicted all negative
  const auto n = ClassificationMetrics::Compute({1, 1}, {0, 0});
  EXPECT_DOUBLE_EQ(n.accuracy, 0.0);
  EXPECT_DOUBLE_EQ(n.positive.recall, 0.0);
  EXPECT_DOUBLE_EQ(n.negative.precision, 0.0);
  EXPECT_DOUBLE_EQ(n.macro.f1, 0.0);
  EXPECT_DOUBLE_EQ(n.weighted.f1, 0.0);
  // empty
  const auto e = ClassificationMetrics::Compute({}, {});
  EXPECT_EQ(e.count, 0);
  EXPECT_DOUBLE_EQ(e.accuracy, 0.0);
}

TEST(RegressionMetricsTest, HandComputed) {
  const auto r = RegressionMetrics::Compute({0.0, 0.5, 0.5, 1.0}, {0.1, 0.4, 0.6, 0.7});
  EXPECT_NEAR(r.mae, 0.15, 1e-12);
  EXPECT_NEAR(r.mse, 0.03, 1e-12);
  EXPECT_NEAR(r.rmse, std::sqrt(0.03), 1e-12);
  EXPECT_NEAR(r.r2, 0.76, 1e-12);
  EXPECT_NEAR(r.pearson, 0.3 / std::sqrt(0.105), 1e-12);
  // ranks truth 1, 2.5, 2.5, 4 (tie), predictions 1, 2, 3, 4
  EXPECT_NEAR(r.spearman, 4.5 / std::sqrt(22.5), 1e-12);
}

TEST(RegressionMetricsTest, AverageRanksForTies) {
  EXPECT_EQ(AverageRanks({3.0, 1.0, 3.0, 2.0, 3.0}), (std::vector<double>{4.0, 1.0, 4.0, 2.0, 4.0}));
}

TEST(RegressionMetricsTest, ConstantSidesAreDefined) {
  const auto c = RegressionMetrics::Compute({0.5, 0.5, 0.5}, {0.5, 0.5, 0.5});
  EXPECT_DOUBLE_EQ(c.r2, 1.0);
  EXPECT_DOUBLE_EQ(c.pearson, 0.0);
  EXPECT_DOUBLE_EQ(c.spearman, 0.0);
  const auto d = RegressionMetrics::Compute({0.5, 0.5}, {0.4, 0.7});
  EXPECT_DOUBLE_EQ(d.r2, 0.0);
  const auto p = RegressionMetrics::Compute({0.0, 1.0}, {0.3, 0.3});  // constant predictions
  EXPECT_DOUBLE_EQ(p.pearson, 0.0);
  EXPECT_NEAR(p.r2, 1.0 - (0.09 + 0.49) / 0.5, 1e-12);
}

}  // namespace
}  // namespace gesture::train

TEST(ChoosePlacementThresholdTest, PicksTheF1MaximisingMidpoint) {
  // Sorted by probability: 0.9 (+), 0.8 (+), 0.35 (-), 0.3 (+), 0.1 (-), 0.05 (-).
  // Cutting after 0.8 gives P 1, R 2/3, F1 0.8; after 0.3 gives P 3/4, R 1, F1 6/7 = 0.857 (the best);
  // at 0.5 the F1 is 0.8.
  const std::vector<double> p = {0.1, 0.9, 0.3, 0.8, 0.35, 0.05};
  const std::vector<int> t = {0, 1, 1, 1, 0, 0};
  const auto c = gesture::train::ChoosePlacementThreshold(p, t);
  EXPECT_NEAR(c.threshold, 0.2, 1e-12);  // midway between 0.3 and 0.1
  EXPECT_NEAR(c.f1, 6.0 / 7.0, 1e-12);
  EXPECT_NEAR(c.f1_at_half, 0.8, 1e-12);
  EXPECT_NEAR(c.predicted_rate, 4.0 / 6.0, 1e-12);
  EXPECT_NEAR(c.label_rate, 0.5, 1e-12);
}

TEST(ChoosePlacementThresholdTest, TiesKeepTheHigherThresholdAndGroupsMoveTogether) {
  // Both cuts give F1 2/3: {0.9} -> P 1, R 1/2; {0.9, 0.6, 0.6, 0.6} -> P 2/4, R 1. The higher one wins.
  const std::vector<double> p = {0.9, 0.6, 0.6, 0.6};
  const std::vector<int> t = {1, 1, 0, 0};
  const auto c = gesture::train::ChoosePlacementThreshold(p, t);
  EXPECT_NEAR(c.threshold, 0.75, 1e-12);
  EXPECT_NEAR(c.f1, 2.0 / 3.0, 1e-12);
}

TEST(ChoosePlacementThresholdTest, AProbabilityOfExactlyHalfCountsAsPlacedAtHalf) {
  // At 0.5 the words {0.7 (+), 0.5 (+), 0.5 (-)} are placed: P 2/3, R 2/3, F1 2/3. The best cut takes every
  // word: P 3/4, R 1, F1 6/7, at the lowest probability itself.
  const std::vector<double> p = {0.7, 0.5, 0.5, 0.2};
  const std::vector<int> t = {1, 1, 0, 1};
  const auto c = gesture::train::ChoosePlacementThreshold(p, t);
  EXPECT_NEAR(c.f1_at_half, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(c.threshold, 0.2, 1e-12);
  EXPECT_NEAR(c.f1, 6.0 / 7.0, 1e-12);
  EXPECT_NEAR(c.predicted_rate, 1.0, 1e-12);
}

TEST(ChoosePlacementThresholdTest, NoPositivesKeepsTheDefaultAndSizesAreChecked) {
  const auto c = gesture::train::ChoosePlacementThreshold({0.2, 0.7}, {0, 0});
  EXPECT_EQ(c.threshold, 0.5);
  EXPECT_EQ(c.f1, 0.0);
  EXPECT_NEAR(c.predicted_rate, 0.5, 1e-12);
  EXPECT_THROW(gesture::train::ChoosePlacementThreshold({0.2}, {0, 1}), gesture::Error);
}
