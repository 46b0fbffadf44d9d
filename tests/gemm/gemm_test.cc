#include "gemm/gemm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "support/error_id.h"

namespace gesture::gemm {
namespace {

struct Rng {
  uint64_t state;
  float Next() {  // uniform in [-1, 1)
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<float>(state >> 40) * (2.0f / 16777216.0f) - 1.0f;
  }
};

std::vector<float> Random(size_t count, Rng& rng) {
  std::vector<float> v(count);
  for (float& x : v) x = rng.Next();
  return v;
}

// One LinearForward call against a double-precision reference on a strided layout, with sentinels in the padding
// of every output row; returns the number of failed elements (and reports the first few).
int CheckCase(int m, int n, int k, bool accumulate, bool with_bias, uint64_t seed) {
  Rng rng{seed};
  const int ldx = k + 3, ldw = k + 1, ldo = n + 5;
  const std::vector<float> x = Random(static_cast<size_t>(std::max(m, 1)) * ldx, rng);
  const std::vector<float> w = Random(static_cast<size_t>(n) * ldw, rng);
  const std::vector<float> bias = Random(static_cast<size_t>(n), rng);
  std::vector<float> out = Random(static_cast<size_t>(std::max(m, 1)) * ldo, rng);
  const std::vector<float> before = out;
  const PackedWeights packed(w.data(), n, k, ldw);
  LinearForward({x.data(), m, ldx}, packed, with_bias ? bias.data() : nullptr, {out.data(), ldo}, accumulate);

  int failures = 0;
  for (int r = 0; r < m; ++r) {
    for (int j = 0; j < ldo; ++j) {
      const size_t o = static_cast<size_t>(r) * ldo + j;
      if (j >= n) {  // padding between rows: untouched
        if (out[o] != before[o] && failures++ < 3) ADD_FAILURE() << "padding written at row " << r << " col " << j;
        continue;
      }
      double want = accumulate ? before[o] : 0.0, scale = std::abs(want);
      if (with_bias) {
        want += bias[static_cast<size_t>(j)];
        scale += std::abs(bias[static_cast<size_t>(j)]);
      }
      for (int q = 0; q < k; ++q) {
        const double p = static_cast<double>(x[static_cast<size_t>(r) * ldx + q]) * w[static_cast<size_t>(j) * ldw + q];
        want += p;
        scale += std::abs(p);
      }
      if (std::abs(out[o] - want) > 1e-5 * scale + 1e-30 && failures++ < 3)
        ADD_FAILURE() << "m " << m << " n " << n << " k " << k << " accumulate " << accumulate << " bias " << with_bias
                      << ": out(" << r << ", " << j << ") = " << out[o] << ", reference " << want << " (scale " << scale
                      << ")";
    }
  }
  return failures;
}

TEST(Gemm, MatchesDoubleReferenceOnOddShapes) {
  // rows around the 12-row register tile, widths around the 32-column panel and the 16-lane vector, depths
  // around the k passes (several passes above 512, several column blocks for wide outputs)
  const int rows[] = {1, 5, 11, 12, 13, 25, 37};
  const int widths[] = {1, 15, 16, 17, 31, 32, 33, 70, 300, 1000};
  const int depths[] = {1, 3, 66, 255, 257, 600, 1100};
  uint64_t seed = 1;
  int failures = 0;
  for (int m : rows)
    for (int n : widths)
      for (int k : depths) {
        if (static_cast<double>(m) * n * k > 2e7) continue;  // keep the double reference quick
        for (int mode = 0; mode < 4; ++mode) failures += CheckCase(m, n, k, mode & 1, mode & 2, seed++);
      }
  EXPECT_EQ(failures, 0);
}

TEST(Gemm, EngineShapes) {
  // the Perceiver's tile products: [512 x 256] x [256 x 1024], [512 x 1024] x [1024 x 256], [400 x 66] x [66 x 256]
  EXPECT_EQ(CheckCase(512, 1024, 256, false, true, 7), 0);
  EXPECT_EQ(CheckCase(512, 256, 1024, true, true, 8), 0);
  EXPECT_EQ(CheckCase(400, 256, 66, false, true, 9), 0);
}

TEST(Gemm, ZeroRowsWritesNothing) {
  const std::vector<float> w(6, 1.0f);
  const PackedWeights packed(w.data(), 2, 3, 3);
  std::vector<float> out = {5.0f, 6.0f};
  LinearForward({nullptr, 0, 3}, packed, nullptr, {out.data(), 2}, false);
  EXPECT_EQ(out, (std::vector<float>{5.0f, 6.0f}));
}

TEST(Gemm, CopiesPackTheSameWeights) {
  Rng rng{42};
  const std::vector<float> w = Random(40 * 19, rng), x = Random(7 * 19, rng);
  const PackedWeights packed(w.data(), 40, 19, 19);
  PackedWeights copy;
  copy = packed;
  EXPECT_EQ(copy.out(), 40);
  EXPECT_EQ(copy.in(), 19);
  EXPECT_EQ(copy.size(), packed.size());
  std::vector<float> a(7 * 40), b(7 * 40);
  LinearForward({x.data(), 7, 19}, packed, nullptr, {a.data(), 40}, false);
  LinearForward({x.data(), 7, 19}, copy, nullptr, {b.data(), 40}, false);
  EXPECT_EQ(a, b);
}

TEST(Gemm, PackIntoCallerStorageMatchesPackedWeights) {
  // W [37 x 45] as is (row stride 50) and as its transpose W^T [45 x 37] (row stride 40): the same packed operand
  Rng rng{5};
  const int out = 37, in = 45;
  const std::vector<float> w = Random(static_cast<size_t>(out) * 50, rng), x = Random(13 * in, rng);
  std::vector<float> wt(static_cast<size_t>(in) * 40, 0.0f);
  for (int o = 0; o < out; ++o)
    for (int k = 0; k < in; ++k) wt[static_cast<size_t>(k) * 40 + o] = w[static_cast<size_t>(o) * 50 + k];
  const PackedWeights packed(w.data(), out, in, 50);
  std::vector<float> buffer_a(PackedSize(out, in), -1.0f), buffer_b(PackedSize(out, in), -1.0f);
  const PackedView a = Pack(w.data(), out, in, 50, false, buffer_a.data());
  const PackedView b = Pack(wt.data(), out, in, 40, true, buffer_b.data());
  EXPECT_EQ(a.out, out);
  EXPECT_EQ(b.in, in);
  std::vector<float> ya(13 * out), yb(13 * out), yp(13 * out);
  LinearForward({x.data(), 13, in}, packed, nullptr, {yp.data(), out}, false);
  LinearForward({x.data(), 13, in}, a, nullptr, {ya.data(), out}, false);
  LinearForward({x.data(), 13, in}, b, nullptr, {yb.data(), out}, false);
  EXPECT_EQ(ya, yp);
  EXPECT_EQ(yb, yp);
  EXPECT_EQ(testing::ErrorId([&] { Pack(wt.data(), out, in, 36, true, buffer_b.data()); }), "gemm.shape");
}

TEST(Gemm, RejectsBadShapes) {
  const std::vector<float> w(12, 1.0f), x(12, 1.0f);
  std::vector<float> out(12);
  EXPECT_EQ(testing::ErrorId([&] { PackedWeights(w.data(), 0, 3, 3); }), "gemm.shape");
  EXPECT_EQ(testing::ErrorId([&] { PackedWeights(w.data(), 3, 4, 3); }), "gemm.shape");
  const PackedWeights packed(w.data(), 3, 4, 4);
  EXPECT_EQ(testing::ErrorId([&] {
              LinearForward({x.data(), 2, 3}, packed, nullptr, {out.data(), 3}, false);
            }),
            "gemm.shape");
  EXPECT_EQ(testing::ErrorId([&] {
              LinearForward({x.data(), 2, 4}, packed, nullptr, {out.data(), 2}, false);
            }),
            "gemm.shape");
  EXPECT_EQ(testing::ErrorId([&] {
              LinearForward({x.data(), 2, 4}, PackedWeights(), nullptr, {out.data(), 3}, false);
            }),
            "gemm.shape");
  EXPECT_EQ(testing::ErrorId([&] {
              LinearForward({x.data(), 2, 4}, packed, nullptr, {out.data(), 3}, false);
            }),
            "(no error)");
}

}  // namespace
}  // namespace gesture::gemm
