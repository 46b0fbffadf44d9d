// Forward allocates nothing once its state has the capacity: built with EIGEN_RUNTIME_NO_MALLOC (and asserts on),
// Eigen aborts on any heap allocation while malloc is disallowed. The engine sources are compiled into this test
// with those flags (see CMakeLists.txt); sizes are small so Eigen's own GEMM blocking stays on the stack.
#include <gtest/gtest.h>

#include <random>

#include "predictor/perceiver.h"
#include "test_util.h"

namespace gesture::predictor {
namespace {

class PerceiverNoMallocTest : public ::testing::TestWithParam<int> {};

// cross heads 2: the general first layer; 1: the folded first layer (perceiver.h)
TEST_P(PerceiverNoMallocTest, ForwardDoesNotAllocateAfterWarmUp) {
  const auto a = testing::SmallArchitecture(2, 2, GetParam(), 2);
  PerceiverModel model(a, RandomWeights(a, 2));
  PerceiverState state(model, 8);
  std::mt19937 rng(1);
  std::normal_distribution<float> normal;
  std::vector<float> sentence(static_cast<size_t>(a.sentence_dim)), words(static_cast<size_t>(8 * a.word_dim));
  for (float& v : sentence) v = normal(rng);
  for (float& v : words) v = normal(rng);
  std::vector<float> p(8), i(8), p2(8), i2(8), p3(8), i3(8);
  Forward(model, state, sentence, words.data(), 8, p, i);
  Eigen::internal::set_is_malloc_allowed(false);
  Forward(model, state, sentence, words.data(), 3, p3, i3);
  Forward(model, state, sentence, words.data(), 8, p2, i2);
  Eigen::internal::set_is_malloc_allowed(true);
  // the same call again gives the same bits (the words' split into threads and tiles is fixed)
  EXPECT_EQ(p, p2);
  EXPECT_EQ(i, i2);
  // a 3-word call puts word 0 and 2 into other tiles: only the matrix products' rounding may differ
  EXPECT_NEAR(p[0], p3[0], 1e-6);
  EXPECT_NEAR(i[2], i3[2], 1e-6);
}

INSTANTIATE_TEST_SUITE_P(CrossHeads, PerceiverNoMallocTest, ::testing::Values(1, 2));

}  // namespace
}  // namespace gesture::predictor
