#include "train/corpus_generator.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "speech/textgrid.h"
#include "train/beat2.h"

namespace gesture::train {
namespace {

namespace fs = std::filesystem;

TEST(CorpusGeneratorTest, RoundTripsThroughTheReaderWithThePlantedRule) {
  const fs::path root = fs::temp_directory_path() / ("gesture_corpus_" + std::to_string(::getpid()));
  fs::remove_all(root);
  CorpusParams params;
  params.speakers = 2;
  params.recordings_per_speaker = 16;
  params.sentences_per_recording = 4;
  const auto summary = GeneratePlantedCorpus(root.string(), params);
  EXPECT_EQ(summary.recordings, 32);
  EXPECT_EQ(summary.sentences, 128);
  const auto data = LoadBeat2Dataset(root.string());
  EXPECT_TRUE(data.issues.empty()) << data.issues.front().Format();
  const auto all = data.train_stats.sentences + data.test_stats.sentences;
  EXPECT_EQ(all, summary.sentences);  // the pause rule recovers the generated sentences exactly
  EXPECT_EQ(data.train_stats.words + data.test_stats.words, summary.words);
  EXPECT_EQ(data.train_stats.positive_words + data.test_stats.positive_words, summary.positive_words);
  EXPECT_GT(data.test_stats.sentences, 0);
  // the rule holds word by word
  const auto& planted = PlantedWords();
  for (const auto* split : {&data.train, &data.test})
    for (const auto& s : *split)
      for (size_t i = 0; i < s.words.size(); ++i) {
        const bool is_planted = std::find(planted.begin(), planted.end(), s.words[i]) != planted.end();
        const bool high = s.emotion == Emotion::kAnger || s.emotion == Emotion::kFear || s.emotion == Emotion::kJoy ||
                          s.emotion == Emotion::kSurprise;
        EXPECT_EQ(s.placement(i), is_planted && high) << s.recording << " " << s.words[i];
      }
  fs::remove_all(root);
}

// Rule kArousal: "always" words placed in every emotion, the other planted words only in high arousal, filler
// never; a placed word's intensity is 0.55 + 0.3 arousal, so it rises with the emotion's arousal.
TEST(CorpusGeneratorTest, ArousalRuleDependsOnTheWordClassAndTheEmotion) {
  const fs::path root = fs::temp_directory_path() / ("gesture_corpus_arousal_" + std::to_string(::getpid()));
  fs::remove_all(root);
  CorpusParams params;
  params.speakers = 2;
  params.recordings_per_speaker = 16;
  params.sentences_per_recording = 6;
  params.planted_rate = 0.4;
  params.rule = PlantedRuleKind::kArousal;
  const auto summary = GeneratePlantedCorpus(root.string(), params);
  const auto data = LoadBeat2Dataset(root.string());
  EXPECT_TRUE(data.issues.empty());
  EXPECT_EQ(data.train_stats.positive_words + data.test_stats.positive_words, summary.positive_words);
  const auto& planted = PlantedWords();
  int always_low = 0, gated_high = 0, gated_low = 0;
  for (const auto* split : {&data.train, &data.test})
    for (const auto& s : *split)
      for (size_t i = 0; i < s.words.size(); ++i) {
        const auto at = std::find(planted.begin(), planted.end(), s.words[i]);
        const bool high = EmotionArousal(s.emotion) > 0.6;
        if (at == planted.end()) {
          EXPECT_FALSE(s.placement(i)) << s.words[i];
          continue;
        }
        const bool always = IsAlwaysPlantedWord(static_cast<size_t>(at - planted.begin()));
        EXPECT_EQ(s.placement(i), always || high) << s.recording << " " << s.words[i];
        if (s.placement(i)) EXPECT_NEAR(s.intensity[i], 0.55 + 0.3 * EmotionArousal(s.emotion), 1e-3);
        always_low += always && !high;
        gated_high += !always && high;
        gated_low += !always && !high;
      }
  EXPECT_GT(always_low, 0);
  EXPECT_GT(gated_high, 0);
  EXPECT_GT(gated_low, 0);
  EXPECT_GT(EmotionArousal(Emotion::kAnger), EmotionArousal(Emotion::kJoy));
  EXPECT_GT(ArousalRule(0, Emotion::kAnger).score, ArousalRule(0, Emotion::kNeutral).score);
  EXPECT_EQ(ArousalRule(1, Emotion::kSadness).type, "05_iconic_l");
  fs::remove_all(root);
}

TEST(CorpusGeneratorTest, ShortLongAndUtf16FormsReadTheSame) {
  const std::vector<TierInterval> tier = {{0, 0.5, ""}, {0.5, 0.8, "huge"}, {0.8, 1.0, "ball"}, {1.0, 1.5, ""}};
  for (const std::string& text :
       {FormatTextGrid(tier, 1.5, TextGridForm::kLong), FormatTextGrid(tier, 1.5, TextGridForm::kShort),
        ToUtf16Le(FormatTextGrid(tier, 1.5, TextGridForm::kLong))}) {
    const auto t = speech::ParseTextGrid(text, "x.TextGrid");
    ASSERT_EQ(t.words.size(), 2u);
    EXPECT_EQ(t.words[0].word, "huge");
    EXPECT_DOUBLE_EQ(t.words[1].start_ms, 800.0);
  }
}

}  // namespace
}  // namespace gesture::train
