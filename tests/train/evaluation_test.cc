#include "train/evaluation.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"

namespace gesture::train {
namespace {

std::vector<Sentence> Sentences() {
  Sentence a;
  a.recording = "1_a_0_73_73";
  a.emotion = Emotion::kAnger;
  a.text = "a huge ball";
  a.words = {"a", "huge", "ball"};
  a.intensity = {0.0f, 0.7f, 0.1f};
  Sentence b = a;
  b.recording = "1_a_0_1_1";
  b.emotion = Emotion::kNeutral;
  b.text = "the tree";
  b.words = {"the", "tree"};
  b.intensity = {0.0f, 0.5f};
  return {a, b};
}

TEST(EvaluationTest, MajorityUsesTrainingSplit) {
  const auto s = Sentences();
  const auto r = EvaluateMajority(s, s);
  EXPECT_EQ(r.placement.count, 5);
  EXPECT_DOUBLE_EQ(r.placement.accuracy, 4.0 / 5.0);
  EXPECT_NEAR(r.intensity.mae, (0.26 + 0.44 + 0.16 + 0.26 + 0.24) / 5.0, 1e-6);
}

TEST(EvaluationTest, PredictionsFileMatchesByRecordingThenText) {
  const auto s = Sentences();
  const auto path = (std::filesystem::temp_directory_path() / ("preds_" + std::to_string(::getpid()) + ".json")).string();
  nlohmann::json j = PredictionsTemplate(s);
  j["sentences"][0]["intensity"] = {0.2, 0.9, 0.1};
  j["sentences"][1].erase("recording");  // matched by text alone
  j["sentences"][1]["intensity"] = {0.6, 0.4};
  WriteFileAtomic(path, j.dump());
  const auto r = EvaluatePredictionsFile(path, s, "llm");
  EXPECT_EQ(r.placement.true_positive, 1);
  EXPECT_EQ(r.placement.false_positive, 1);  // "the" 0.6 > 0.5
  EXPECT_NEAR(r.intensity.mae, (0.2 + 0.2 + 0.0 + 0.6 + 0.1) / 5.0, 1e-6);
  j["sentences"].erase(1);
  WriteFileAtomic(path, j.dump());
  try {
    EvaluatePredictionsFile(path, s);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "eval.predictions_missing");
  }
  j["sentences"][0]["intensity"] = {0.2, "x", 0.1};
  WriteFileAtomic(path, j.dump());
  try {
    EvaluatePredictionsFile(path, s);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "eval.predictions");
    EXPECT_EQ(e.where().field, "sentences[0].intensity[1]");
  }
  std::filesystem::remove(path);
}

TEST(EvaluationTest, MarkdownHasOneRowPerResult) {
  const auto s = Sentences();
  const auto table = MarkdownTable({EvaluateMajority(s, s)});
  EXPECT_NE(table.find("| majority class | 80.00 |"), std::string::npos) << table;
}

}  // namespace
}  // namespace gesture::train
