#include "bert/packed_linear.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <tuple>

namespace gesture::bert {
namespace {

// Against Eigen's product, on shapes that are not multiples of the panel rows or the token block, with every
// kernel this CPU can run (SSE2 always; AVX2 and AVX-512 where present).
TEST(PackedLinearTest, MatchesEigenOnRaggedShapes) {
  std::cout << "widest kernel on this CPU: " << PackedLinear::Lanes() << " lanes\n";
  for (int lanes : {4, 8, 16}) {
    if (lanes > PackedLinear::Lanes()) continue;
    for (auto [out, in, n] : {std::tuple{1, 1, 1}, {7, 5, 3}, {33, 17, 7}, {100, 64, 13}, {384, 384, 42}}) {
      const Eigen::MatrixXf w = Eigen::MatrixXf::Random(out, in);
      const Eigen::VectorXf b = Eigen::VectorXf::Random(out);
      Eigen::MatrixXf x = Eigen::MatrixXf::Zero(in, PackedLinear::PaddedTokens(n));
      x.leftCols(n).setRandom();
      Eigen::MatrixXf y = Eigen::MatrixXf::Constant(out, n, 1e9f);
      const PackedLinear fc(w, b, lanes);
      EXPECT_EQ(fc.out(), out);
      EXPECT_EQ(fc.in(), in);
      fc.Apply(x.data(), n, y.data());
      const Eigen::MatrixXf want = (w * x.leftCols(n)).colwise() + b;
      EXPECT_LT((y - want).cwiseAbs().maxCoeff(), 1e-4f * std::max(1, in / 16))
          << out << "x" << in << " n=" << n << " lanes=" << lanes;
    }
  }
  EXPECT_EQ(PackedLinear::PaddedTokens(43) % PackedLinear::PaddedTokens(1), 0);
  EXPECT_GE(PackedLinear::PaddedTokens(43), 43);
}

}  // namespace
}  // namespace gesture::bert
