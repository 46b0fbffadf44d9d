#include "predictor/row_math.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace gesture::predictor::rows {
namespace {

double ExactGelu(double x) { return 0.5 * x * std::erfc(-x / std::numbers::sqrt2); }

// Every length from 1 to 40 exercises the masked tails of the 16-lane loops.
std::vector<int> Lengths() {
  std::vector<int> n;
  for (int k = 1; k <= 40; ++k) n.push_back(k);
  n.push_back(1024);
  return n;
}

TEST(RowMathTest, GeluIsWithinItsDocumentedErrorAndExactlyReluFarOut) {
  const int n = 1 << 18;
  std::vector<float> x(n);
  for (int i = 0; i < n; ++i) x[i] = -12.0f + 24.0f * static_cast<float>(i) / n;
  std::vector<float> y = x;
  GeluInPlace(y.data(), n);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(y[i] - ExactGelu(x[i])));
#if defined(__AVX512F__)
  EXPECT_LT(worst, 4e-7);  // the fitted table
#else
  EXPECT_LT(worst, 1.6e-6);  // Eigen's erf (portable build)
#endif
  // near 0 the error is relative: GELU(x) ~ x / 2
  for (float v : {1e-3f, -1e-3f, 1e-6f, 0.0f}) {
    float g = v;
    GeluInPlace(&g, 1);
    EXPECT_NEAR(g, ExactGelu(v), 1e-7 * std::abs(v) + 1e-30) << v;
  }
  for (float v : {6.0f, 50.0f, 1e20f}) {
    float pos = v, neg = -v;
    GeluInPlace(&pos, 1);
    GeluInPlace(&neg, 1);
    EXPECT_EQ(pos, v);
    EXPECT_EQ(neg, 0.0f);
  }
}

TEST(RowMathTest, EveryLengthTouchesExactlyItsOwnFloats) {
  std::mt19937 rng(3);
  std::normal_distribution<float> normal(0.0f, 2.0f);
  for (int n : Lengths()) {
    std::vector<float> x(n + 1), shift(n), bias(n);
    for (float& v : x) v = normal(rng);
    for (float& v : shift) v = normal(rng);
    for (float& v : bias) v = normal(rng);
    const float guard = x[n] = 123.0f;
    std::vector<float> y = x;
    ShiftScaleGeluInPlace(y.data(), shift.data(), 0.7f, bias.data(), n);
    for (int k = 0; k < n; ++k)
      EXPECT_NEAR(y[k], ExactGelu((static_cast<double>(x[k]) + shift[k]) * 0.7 + bias[k]), 2e-6) << n << " " << k;
    EXPECT_EQ(y[n], guard);

    y = x;
    const float max = Max(y.data(), n);
    EXPECT_EQ(max, *std::max_element(x.begin(), x.begin() + n));
    const float sum = ExpShiftedInPlace(y.data(), n, max);
    double want_sum = 0.0;
    for (int k = 0; k < n; ++k) {
      const double e = std::exp(static_cast<double>(x[k] - max));  // the argument as rounded in float
      EXPECT_NEAR(y[k], e, 2.5e-7 * e) << n << " " << k;
      want_sum += e;
    }
    EXPECT_NEAR(sum, want_sum, 1e-6 * want_sum);
    EXPECT_EQ(y[n], guard);

    y = x;
    Scale(y.data(), n, -0.25f);
    for (int k = 0; k < n; ++k) EXPECT_EQ(y[k], x[k] * -0.25f);
    EXPECT_EQ(y[n], guard);
  }
}

TEST(RowMathTest, LayerNormMatchesTheDoublePrecisionDefinition) {
  std::mt19937 rng(5);
  std::normal_distribution<float> normal(0.5f, 3.0f);
  for (int n : Lengths()) {
    std::vector<float> x(n), gamma(n), beta(n), out(n + 1, 7.0f);
    for (float& v : x) v = normal(rng);
    for (float& v : gamma) v = 1.0f + 0.1f * normal(rng);
    for (float& v : beta) v = 0.1f * normal(rng);
    const float eps = 1e-5f;
    LayerNorm(x.data(), n, gamma.data(), beta.data(), eps, out.data());
    double mean = 0.0, var = 0.0;
    for (float v : x) mean += v;
    mean /= n;
    for (float v : x) var += (v - mean) * (v - mean);
    var /= n;
    const double inv_std = 1.0 / std::sqrt(var + eps);
    for (int k = 0; k < n; ++k)
      EXPECT_NEAR(out[k], (x[k] - mean) * inv_std * gamma[k] + beta[k], 2e-6 * (1.0 + std::abs(out[k])))
          << n << " " << k;
    EXPECT_EQ(out[n], 7.0f);
    float got_mean = 0.0f;
    EXPECT_NEAR(MeanInvStd(x.data(), n, eps, got_mean), inv_std, 1e-6 * inv_std);
    EXPECT_NEAR(got_mean, mean, 1e-6 * (1.0 + std::abs(mean)));
    // in place
    std::vector<float> in_place = x;
    LayerNorm(in_place.data(), n, gamma.data(), beta.data(), eps, in_place.data());
    for (int k = 0; k < n; ++k) EXPECT_EQ(in_place[k], out[k]);
  }
}

}  // namespace
}  // namespace gesture::predictor::rows
