#include "predictor/prediction_json.h"

#include <gtest/gtest.h>

namespace gesture::predictor {
namespace {

TEST(PredictionJsonTest, MarkedWordsCarryTheirOverride) {
  const std::string text = "The tiny boat sank";
  const std::vector<WordPrediction> predictions = {{"The", 0, 0.1, false, 0.2},
                                                   {"tiny", 1, 0.2, true, 0.85},
                                                   {"boat", 2, 0.9, false, 0.7},
                                                   {"sank", 3, 0.8, true, 0.6}};
  text::WordOverride force{.word_index = 1, .word = "tiny", .action = text::GestureAction::kForce, .clip = "joy_high"};
  text::WordOverride none{.word_index = 2, .word = "boat", .action = text::GestureAction::kNone};
  text::WordOverride lead{.word_index = 3, .word = "sank", .lead_ms = -40};
  const nlohmann::json j =
      PredictionsToJson("lexical-baseline", true, Emotion::kJoy, text, predictions, {force, none, lead});
  const nlohmann::json& w = j["words"];
  ASSERT_EQ(w.size(), 4u);
  EXPECT_FALSE(w[0].contains("override"));
  EXPECT_EQ(w[1]["override"], "force");
  EXPECT_EQ(w[1]["override_clip"], "joy_high");
  EXPECT_FALSE(w[1].contains("override_bin"));
  EXPECT_FALSE(w[1].contains("override_lead_ms"));
  EXPECT_EQ(w[2]["override"], "none");
  EXPECT_EQ(w[3]["override"], "lead");
  EXPECT_EQ(w[3]["override_lead_ms"], -40);
  EXPECT_EQ(w[1]["char_begin"], 4);
  // Without overrides the document is the one it always was.
  const nlohmann::json plain = PredictionsToJson("lexical-baseline", true, Emotion::kJoy, text, predictions);
  for (const auto& entry : plain["words"]) EXPECT_EQ(entry.size(), 7u) << entry.dump();
}

}  // namespace
}  // namespace gesture::predictor
