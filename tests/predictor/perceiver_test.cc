#include "predictor/perceiver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "test_util.h"

namespace gesture::predictor {
namespace {

using testing::SmallArchitecture;

Matrix RandomInputs(int words, const ArchitectureConfig& a, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Matrix x(words, a.input_tokens());
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = normal(rng);
  // one sentence: every word shares h_s
  for (int w = 1; w < words; ++w) x.row(w).head(a.sentence_dim) = x.row(0).head(a.sentence_dim);
  return x;
}

// Runs the optimized Forward on rows of `inputs` (one sentence) and returns [W x 2].
Matrix Optimized(const PerceiverModel& model, PerceiverState& state, const Matrix& inputs) {
  const auto& a = model.config();
  const int words = static_cast<int>(inputs.rows());
  std::vector<float> sentence(inputs.row(0).data(), inputs.row(0).data() + a.sentence_dim);
  Matrix e_n = inputs.rightCols(a.word_dim);
  std::vector<float> p(static_cast<size_t>(words)), i(static_cast<size_t>(words));
  Forward(model, state, sentence, e_n.data(), words, p, i);
  Matrix out(words, 2);
  for (int w = 0; w < words; ++w) out.row(w) << p[static_cast<size_t>(w)], i[static_cast<size_t>(w)];
  return out;
}

struct Case {
  int depth, blocks, cross_heads, self_heads, words;
};

class OptimizedMatchesReference : public ::testing::TestWithParam<Case> {};

TEST_P(OptimizedMatchesReference, To1e5) {
  const Case c = GetParam();
  const auto a = SmallArchitecture(c.depth, c.blocks, c.cross_heads, c.self_heads);
  PerceiverModel model(a, RandomWeights(a, 11 + static_cast<uint64_t>(c.depth * 10 + c.blocks)));
  PerceiverState state(model, 4);  // tiles of 4 words: most cases span several tiles
  const Matrix inputs = RandomInputs(c.words, a, 5);
  const Matrix want = ReferenceForward(model, inputs);
  const Matrix got = Optimized(model, state, inputs);
  EXPECT_LE((want - got).cwiseAbs().maxCoeff(), 1e-5f) << "want\n" << want << "\ngot\n" << got;
  // outputs must depend on the word: a constant model would pass the comparison trivially
  EXPECT_GT(want.col(0).maxCoeff() - want.col(0).minCoeff(), 1e-4f);
  EXPECT_GT(want.col(1).maxCoeff() - want.col(1).minCoeff(), 1e-4f);
}

INSTANTIATE_TEST_SUITE_P(Configs, OptimizedMatchesReference,
                         ::testing::Values(Case{1, 1, 1, 2, 5}, Case{1, 0, 1, 2, 3}, Case{2, 1, 1, 2, 7},
                                           Case{2, 2, 2, 4, 6}, Case{3, 1, 2, 1, 2}, Case{1, 4, 1, 8, 12}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           const Case& c = info.param;
                           return "depth" + std::to_string(c.depth) + "_sa" + std::to_string(c.blocks) + "_xheads" +
                                  std::to_string(c.cross_heads) + "_heads" + std::to_string(c.self_heads) + "_words" +
                                  std::to_string(c.words);
                         });

TEST(PerceiverTest, StateReuseAcrossSentencesAndBatchIndependence) {
  const auto a = SmallArchitecture(2, 1);
  PerceiverModel model(a, RandomWeights(a, 3));
  PerceiverState state(model);
  const Matrix first = RandomInputs(6, a, 1), second = RandomInputs(3, a, 2);
  const Matrix a1 = Optimized(model, state, first);
  Optimized(model, state, second);
  const Matrix a2 = Optimized(model, state, first);
  EXPECT_EQ(a1, a2);  // nothing of the previous sentence leaks
  // a word's result does not depend on the other words of the batch
  for (int w = 0; w < 6; ++w) {
    const Matrix alone = Optimized(model, state, first.middleRows(w, 1));
    EXPECT_LE((alone.row(0) - a1.row(w)).cwiseAbs().maxCoeff(), 1e-5f);
  }
}

// With several threads the last words of a call are cut into (segment, half of the latent rows) tasks that any
// thread may run (Forward); the results must be those of one thread, bit for bit, however the tasks fell (and
// with tiles of several words too). Repeated, because which thread runs which task changes from call to call.
TEST(PerceiverTest, WordsSplitAcrossThreadsGiveOneThreadsResultsExactly) {
  ArchitectureConfig odd = SmallArchitecture(2, 1);
  odd.num_latents = 7;  // halves of 3 and 4 rows
  const ArchitectureConfig configs[] = {SmallArchitecture(1, 1), SmallArchitecture(1, 0), SmallArchitecture(2, 2, 2, 4),
                                        SmallArchitecture(3, 1, 2, 1), odd};
  const int eigen_threads = Eigen::nbThreads();
  int config_index = 0;
  for (const auto& a : configs) {
    PerceiverModel model(a, RandomWeights(a, 11));
    PerceiverState one(model, 1, 1), two(model, 1, 2), tiles_of_three(model, 3, 2);
    for (int words : {1, 2, 3, 5}) {
      const Matrix inputs = RandomInputs(words, a, static_cast<uint32_t>(100 + words));
      Eigen::setNbThreads(1);
      const Matrix want = Optimized(model, one, inputs);
      EXPECT_LE((want - ReferenceForward(model, inputs)).cwiseAbs().maxCoeff(), 1e-5f);
      Eigen::setNbThreads(2);
      for (int repeat = 0; repeat < 20; ++repeat)
        ASSERT_EQ(Optimized(model, two, inputs), want) << "config " << config_index << ", " << words << " words";
      EXPECT_EQ(Optimized(model, tiles_of_three, inputs), want) << "config " << config_index << ", tiles of 3";
    }
    ++config_index;
  }
  Eigen::setNbThreads(eigen_threads);
}

TEST(PerceiverTest, PaperConfigurationMatchesReference) {
  ArchitectureConfig a;  // 128 latents x 256, 1 cross head, 8 self heads, depth 1, 1 block
  PerceiverModel model(a, RandomWeights(a, 1));
  PerceiverState state(model);
  const Matrix inputs = RandomInputs(3, a, 9);
  const Matrix want = ReferenceForward(model, inputs);
  EXPECT_LE((want - Optimized(model, state, inputs)).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(PerceiverTest, PositionFeaturesFollowTheDocumentedFormula) {
  const auto a = SmallArchitecture(1, 1);
  PerceiverModel model(a, RandomWeights(a, 1));
  const Matrix& f = model.position_features();
  ASSERT_EQ(f.rows(), 484);
  ASSERT_EQ(f.cols(), 2 * 3 + 1);
  const int t = 100;
  const double x = -1.0 + 2.0 * t / 483.0;
  const double w2 = 1.0 + (484.0 / 2.0 - 1.0) * 1.0 / 2.0;  // second of three bands
  EXPECT_FLOAT_EQ(f(t, 1), static_cast<float>(std::sin(std::numbers::pi * w2 * x)));
  EXPECT_FLOAT_EQ(f(t, 3 + 2), static_cast<float>(std::cos(std::numbers::pi * 242.0 * x)));
  EXPECT_FLOAT_EQ(f(0, 6), -1.0f);
  EXPECT_FLOAT_EQ(f(483, 6), 1.0f);
}

TEST(PerceiverTest, RejectsWrongShapesAndInputs) {
  const auto a = SmallArchitecture(1, 1);
  auto weights = RandomWeights(a, 1);
  weights.layers[0].cross_attn.k_proj.weight = Matrix::Zero(4, 5);
  EXPECT_EQ(testing::ErrorId([&] { PerceiverModel(a, weights); }), "model.shape");
  PerceiverModel model(a, RandomWeights(a, 1));
  PerceiverState state(model);
  std::vector<float> short_sentence(10), words(100), p(1), i(1);
  EXPECT_EQ(testing::ErrorId([&] { Forward(model, state, short_sentence, words.data(), 1, p, i); }), "predictor.input");
}

TEST(PerceiverTest, FlopCounts) {
  ArchitectureConfig paper;
  const FlopCount one = CountFlops(paper, 1), many = CountFlops(paper, 40);
  // hand count for the paper configuration, per word: K,V 2*2*484*66*256; Q 2*128*256*256; scores+AV
  // 2*2*128*484*256; out 2*128*256*256; 2 FFNs 2 * 2*2*128*256*1024; SA QKVO 4*2*128*256^2, scores+AV
  // 2*2*128*128*256; heads 2*2*256
  const double hand = 2.0 * 2 * 484 * 66 * 256 + 2.0 * 128 * 256 * 256 + 2.0 * 2 * 128 * 484 * 256 +
                      2.0 * 128 * 256 * 256 + 2 * (2.0 * 2 * 128 * 256 * 1024) + 4 * 2.0 * 128 * 256 * 256 +
                      2.0 * 2 * 128 * 128 * 256 + 2.0 * 2 * 256;
  EXPECT_DOUBLE_EQ(one.model, hand);
  EXPECT_DOUBLE_EQ(many.model, hand);
  EXPECT_LT(many.executed, one.executed);
  EXPECT_LT(one.executed, one.model);
}

}  // namespace
}  // namespace gesture::predictor
