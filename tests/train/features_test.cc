#include "train/features.h"

#include <gtest/gtest.h>

#include <memory>

#include "core/emotion.h"
#include "support/error_id.h"

namespace gesture::train {
namespace {

using gesture::testing::ErrorWhat;

// h_s = 1, 2, 3 for every sentence, so the test sees where the sentence part lands.
class FixedSentenceEncoder : public text::SentenceEncoder {
 public:
  int dim() const override { return 3; }
  void Encode(std::string_view, std::span<float> out) const override {
    for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(i + 1);
  }
};

// 2-d vectors: each word, and every emotion label as (10 k, -10 k) for the k-th emotion.
FeatureExtractor Extractor() {
  std::vector<std::string> words = {"ball", "huge"};
  std::vector<float> values = {2, 4, 6, 8};
  float k = 1;
  for (Emotion e : kAllEmotions) {
    words.emplace_back(EmotionName(e));
    values.insert(values.end(), {10 * k, -10 * k});
    ++k;
  }
  predictor::ArchitectureConfig arch;
  arch.sentence_dim = 3;
  arch.word_dim = 2;
  return FeatureExtractor(arch, std::make_shared<const text::WordVectors>(2, words, values),
                          std::make_shared<const FixedSentenceEncoder>());
}

Sentence MakeSentence(const std::string& text, std::vector<float> intensity, Emotion emotion) {
  Sentence s;
  s.recording = "rec_7";
  s.text = text;
  s.intensity = std::move(intensity);
  s.emotion = emotion;
  return s;
}

TEST(FeaturesTest, SentenceVectorThenOneRowPerWordAveragedWithTheEmotion) {
  const FeatureExtractor features = Extractor();
  const Emotion emotion = kAllEmotions[1];  // its label vector is (20, -20)
  const SentenceFeatures f = features.Encode(MakeSentence("ball huge zzz", {0.1f, 0.9f, 0.0f}, emotion));
  EXPECT_EQ(f.num_words, 3);
  EXPECT_EQ(f.sentence, (std::vector<float>{1, 2, 3}));
  // (e_w + e_emo) / 2 per word; an unknown word's e_w is zero
  EXPECT_EQ(f.words, (std::vector<float>{11, -8, 13, -6, 10, -10}));
  EXPECT_EQ(features.vectors().dim(), 2);
}

TEST(FeaturesTest, AWordCountThatDiffersFromTheLabelsIsAnError) {
  const FeatureExtractor features = Extractor();
  EXPECT_EQ(ErrorWhat([&] { features.Encode(MakeSentence("ball huge", {0.5f}, Emotion::kNeutral)); }),
            "[gesture.train.words] sentence 'ball huge' of rec_7 splits into 2 words but has 1 labels");
  EXPECT_EQ(ErrorWhat([&] { features.Encode(MakeSentence("", {0.5f}, Emotion::kNeutral)); }),
            "[gesture.train.words] sentence '' of rec_7 splits into 0 words but has 1 labels");
}

}  // namespace
}  // namespace gesture::train
