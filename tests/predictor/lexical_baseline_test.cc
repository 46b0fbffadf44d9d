#include "predictor/lexical_baseline.h"

#include <gtest/gtest.h>

#include "test_util.h"
#include "text/words.h"

namespace gesture::predictor {
namespace {

const WordPrediction& Find(const std::vector<WordPrediction>& ps, const std::string& word) {
  for (const auto& p : ps) {
    if (p.word == word) return p;
  }
  throw std::runtime_error("no word " + word);
}

TEST(LexicalBaselineTest, RulesAsDocumented) {
  auto baseline = MakeLexicalBaseline();
  EXPECT_TRUE(baseline->meaningful());
  const std::string text = "The huge wave rolled over my little boat, honestly.";
  const auto ps = baseline->Predict(text, Emotion::kNeutral);
  ASSERT_EQ(ps.size(), text::SplitWords(text).size());
  const double arousal = EmotionArousal(Emotion::kNeutral);
  // depictive: built-in list ("huge", "over", "little") and inflected forms ("rolled" -> "roll")
  for (const char* w : {"huge", "rolled", "over", "little"}) {
    EXPECT_NEAR(Find(ps, w).placement_probability, 0.80 * (0.75 + 0.5 * arousal), 1e-12) << w;
    EXPECT_TRUE(Find(ps, w).placement) << w;
    EXPECT_NEAR(Find(ps, w).intensity, 1.0 * (0.4 + 0.6 * arousal), 1e-12) << w;
  }
  // concrete (Empath: ship/ocean categories hold "boat" or "wave")
  EXPECT_NEAR(Find(ps, "boat").placement_probability, 0.60 * (0.75 + 0.5 * arousal), 1e-12);
  // function and content words
  EXPECT_NEAR(Find(ps, "The").placement_probability, 0.05 * (0.75 + 0.5 * arousal), 1e-12);
  EXPECT_FALSE(Find(ps, "my").placement);
  EXPECT_NEAR(Find(ps, "honestly").placement_probability, 0.30 * (0.75 + 0.5 * arousal), 1e-12);
  for (size_t i = 0; i < ps.size(); ++i) EXPECT_EQ(ps[i].word_index, static_cast<int>(i));
}

TEST(LexicalBaselineTest, ArousalRaisesIntensity) {
  auto baseline = MakeLexicalBaseline();
  const auto angry = baseline->Predict("a giant explosion", Emotion::kAnger);
  const auto sad = baseline->Predict("a giant explosion", Emotion::kSadness);
  EXPECT_GT(angry[1].intensity, sad[1].intensity);
  EXPECT_GT(angry[1].placement_probability, sad[1].placement_probability);
  EXPECT_GT(EmotionArousal(Emotion::kFear), EmotionArousal(Emotion::kNeutral));
}

TEST(LexicalBaselineTest, MissingLexiconIsAnError) {
  EXPECT_EQ(testing::ErrorId([] { MakeLexicalBaseline({.empath_path = "/nonexistent/categories.tsv"}); }),
            "lexicon.read");
  const std::string path = testing::TempDir() + "/bad.tsv";
  testing::WriteBytes(path, "no-tab-here\n");
  EXPECT_EQ(testing::ErrorId([&] { MakeLexicalBaseline({.empath_path = path}); }), "lexicon.read");
}

}  // namespace
}  // namespace gesture::predictor
