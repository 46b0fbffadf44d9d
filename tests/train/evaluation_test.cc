#include "train/evaluation.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/file_util.h"
#include "support/temp_dir.h"
#include "text/words.h"
#include "train/corpus_generator.h"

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
  const auto path =
      (std::filesystem::temp_directory_path() / ("preds_" + std::to_string(::getpid()) + ".json")).string();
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

// Places every word at probability 0.4; `threshold` is what its config.json would store.
class FixedPredictor : public predictor::Predictor {
 public:
  explicit FixedPredictor(std::optional<double> threshold) : threshold_(threshold) {}
  std::string name() const override { return "fixed"; }
  bool meaningful() const override { return true; }
  std::optional<double> placement_threshold() const override { return threshold_; }
  std::vector<WordPrediction> Predict(std::string_view text, Emotion, std::span<const WordTiming>) override {
    std::vector<WordPrediction> out;
    for (const auto& word : text::SplitWords(text)) {
      WordPrediction p;
      p.word = word.text;
      p.word_index = static_cast<int>(out.size());
      p.placement_probability = 0.4;
      p.placement = threshold_ && 0.4 >= *threshold_;
      p.intensity = 0.4;
      out.push_back(p);
    }
    return out;
  }

 private:
  std::optional<double> threshold_;
};

TEST(EvaluationTest, SampleTakesEveryKthSentence) {
  std::vector<Sentence> ten(10, Sentences()[0]);
  for (size_t i = 0; i < ten.size(); ++i) ten[i].recording = std::to_string(i);
  std::vector<std::string> picked;
  for (const auto& s : SampleSentences(ten, 3)) picked.push_back(s.recording);
  EXPECT_EQ(picked, (std::vector<std::string>{"0", "3", "6"}));
  EXPECT_EQ(SampleSentences(ten, 0).size(), 10u);
  EXPECT_EQ(SampleSentences(ten, 10).size(), 10u);
  EXPECT_EQ(SampleSentences(ten, 20).size(), 10u);
}

// A calibrated model is scored at its stored threshold and at 0.5; one at 0.5 (or without one) once.
TEST(EvaluationTest, StoredThresholdAndHalfAreBothScored) {
  const auto s = Sentences();
  FixedPredictor calibrated(0.35);
  const auto rows = EvaluateAtStoredThreshold(calibrated, s);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].name, "fixed @ 0.35 (stored)");
  EXPECT_EQ(rows[1].name, "fixed @ 0.5");
  EXPECT_EQ(rows[0].placement.true_positive + rows[0].placement.false_positive, 5) << "every word at 0.4 >= 0.35";
  EXPECT_EQ(rows[1].placement.true_positive + rows[1].placement.false_positive, 0) << "no word at 0.4 >= 0.5";
  FixedPredictor half(0.5), none(std::nullopt);
  ASSERT_EQ(EvaluateAtStoredThreshold(half, s).size(), 1u);
  EXPECT_EQ(EvaluateAtStoredThreshold(none, s)[0].name, "fixed");
}

// LoadEvalDataset + Evaluate + EvalReportToJson on a small planted corpus: the sample, the rows, the JSON.
TEST(EvaluationTest, EvaluatesASampledTestSplit) {
  const std::string root = testing::TempDir("evaluation") + "/corpus";
  GeneratePlantedCorpus(root, {.speakers = 3, .recordings_per_speaker = 4, .sentences_per_recording = 3});
  EvalParams params;
  params.dataset.split.train_percent = 50;
  const Beat2Dataset all = LoadEvalDataset(root, params);
  ASSERT_GT(all.test.size(), 4u);
  params.max_sentences = 4;
  const Beat2Dataset data = LoadEvalDataset(root, params);
  ASSERT_EQ(data.test.size(), 4u);
  EXPECT_EQ(data.test_stats.sentences, 4);
  EXPECT_EQ(data.train.size(), all.train.size()) << "only the test split is sampled";
  std::ostringstream log;
  const auto rows = Evaluate(data, params, log);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].name, "majority class");
  EXPECT_EQ(rows[1].name, "lexical baseline");
  EXPECT_EQ(rows[1].placement.count, data.test_stats.words);
  const nlohmann::json j = EvalReportToJson(data, rows);
  EXPECT_EQ(j["data"], root);
  EXPECT_EQ(j["test"]["sentences"], 4);
  ASSERT_EQ(j["results"].size(), 2u);
  EXPECT_EQ(j["results"][1]["name"], "lexical baseline");
  params.baselines = false;
  EXPECT_TRUE(Evaluate(data, params, log).empty());
  EXPECT_TRUE(log.str().empty());
  Beat2Dataset empty = data;
  empty.test.clear();
  try {
    Evaluate(empty, params, log);
    ADD_FAILURE() << "no error for an empty test split";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "[gesture.eval.data] " + root + ": the test split of " + root + " is empty");
  }
}

}  // namespace
}  // namespace gesture::train
