#include "predictor/predictor.h"

#include <gtest/gtest.h>

#include "predictor/lexical_baseline.h"
#include "test_util.h"
#include "text/words.h"

namespace gesture::predictor {
namespace {

using testing::ErrorId;
using testing::TempDir;
using testing::TestVectors;

LoadedModel SmallModel(const std::string& dir, const std::string& vectors_path = "absent/vectors.bin") {
  ModelConfig config;
  config.architecture = testing::SmallArchitecture(2, 1);
  config.word_embeddings.path = vectors_path;
  SaveModelDirectory(dir, config, RandomWeights(config.architecture, 7));
  return LoadModelDirectory(dir);
}

TEST(PerceiverPredictorTest, EveryWordGetsAPredictionFromTheDocumentedInputs) {
  const std::string dir = TempDir() + "/m";
  auto vectors = TestVectors();
  auto predictor = MakePerceiverPredictor(SmallModel(dir), {.word_vectors = vectors});
  EXPECT_FALSE(predictor->meaningful());
  const std::string text = "The ball was huge. And it rolled down the hill!";
  const auto predictions = predictor->Predict(text, Emotion::kJoy);
  const auto words = text::SplitWords(text);
  ASSERT_EQ(predictions.size(), words.size());

  // Recompute the second sentence by hand: h_s from the projected encoder, e_n = (e_w + e_joy) / 2.
  const LoadedModel model = LoadModelDirectory(dir);
  text::ProjectedWordVectorEncoder encoder(vectors);
  const auto& a = model.config.architecture;
  const int first = 4, count = 6;
  std::vector<float> h_s(384), e_w(100), e_joy(100);
  encoder.Encode("And it rolled down the hill", h_s);
  text::EmbedWord(*vectors, "joy", e_joy);
  Matrix inputs(count, a.input_tokens());
  for (int k = 0; k < count; ++k) {
    text::EmbedWord(*vectors, words[static_cast<size_t>(first + k)].normalized, e_w);
    for (int j = 0; j < 384; ++j) inputs(k, j) = h_s[static_cast<size_t>(j)];
    for (int j = 0; j < 100; ++j)
      inputs(k, 384 + j) = (e_w[static_cast<size_t>(j)] + e_joy[static_cast<size_t>(j)]) / 2;
  }
  const Matrix want = ReferenceForward(*model.model, inputs);
  for (int k = 0; k < count; ++k) {
    const auto& p = predictions[static_cast<size_t>(first + k)];
    EXPECT_EQ(p.word_index, first + k);
    EXPECT_EQ(p.word, words[static_cast<size_t>(first + k)].text);
    EXPECT_NEAR(p.placement_probability, want(k, 0), 1e-5);
    EXPECT_NEAR(p.intensity, want(k, 1), 1e-5);
    EXPECT_EQ(p.placement, p.placement_probability >= 0.5);
  }
  // the emotion changes the answer
  const auto sad = predictor->Predict(text, Emotion::kSadness);
  EXPECT_NE(sad[5].placement_probability, predictions[5].placement_probability);
}

TEST(PerceiverPredictorTest, LongInputIsChunkedNotTruncated) {
  auto predictor = MakePerceiverPredictor(SmallModel(TempDir() + "/m"), {.word_vectors = TestVectors()});
  std::string text;
  for (int i = 0; i < 95; ++i) text += (i % 3 ? "ball " : "huge ");
  const auto predictions = predictor->Predict(text, Emotion::kNeutral);
  ASSERT_EQ(predictions.size(), 95u);
  for (int i = 0; i < 95; ++i) EXPECT_EQ(predictions[static_cast<size_t>(i)].word_index, i);
  EXPECT_TRUE(predictor->Predict("", Emotion::kNeutral).empty());
}

TEST(PerceiverPredictorTest, TimedPausesSplitSentencesAsInTraining) {
  auto predictor = MakePerceiverPredictor(SmallModel(TempDir() + "/m"), {.word_vectors = TestVectors()});
  // 300 ms of silence after the third word: with timings the model sees two sentences, exactly as if the two
  // halves had been given alone; without timings one sentence.
  const std::string text = "the huge ball was huge";
  std::vector<WordTiming> timings;
  for (int i = 0; i < 5; ++i) {
    const double start = i * 250.0 + (i >= 3 ? 300.0 : 0.0);
    timings.push_back({.start_ms = start, .end_ms = start + 200.0});
  }
  const auto timed = predictor->Predict(text, Emotion::kJoy, timings);
  const auto first = predictor->Predict("the huge ball", Emotion::kJoy);
  const auto second = predictor->Predict("was huge", Emotion::kJoy);
  const auto untimed = predictor->Predict(text, Emotion::kJoy);
  ASSERT_EQ(timed.size(), 5u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(timed[i].placement_probability, first[i].placement_probability);
  for (size_t i = 0; i < 2; ++i) EXPECT_EQ(timed[3 + i].placement_probability, second[i].placement_probability);
  EXPECT_NE(timed[0].placement_probability, untimed[0].placement_probability);
  EXPECT_EQ(ErrorId([&] { predictor->Predict(text, Emotion::kJoy, std::span(timings).first(4)); }),
            "text.sentence_timings");
}

TEST(PerceiverPredictorTest, ProviderErrors) {
  const std::string dir = TempDir() + "/m";
  EXPECT_EQ(ErrorId([&] { MakePerceiverPredictor(SmallModel(dir)); }), "embeddings.missing");
  EXPECT_EQ(ErrorId([&] { MakePerceiverPredictor(SmallModel(dir), {.word_vectors = TestVectors(50)}); }),
            "model.config");
  auto no_emotions =
      std::make_shared<const text::WordVectors>(100, std::vector<std::string>{"ball"}, std::vector<float>(100));
  EXPECT_EQ(ErrorId([&] { MakePerceiverPredictor(SmallModel(dir), {.word_vectors = no_emotions}); }),
            "embeddings.emotion_missing");
}

TEST(PerceiverPredictorTest, WordVectorsFromTheConfigRelativeToTheModelDirectory) {
  const std::string dir = TempDir() + "/m";
  std::filesystem::create_directories(dir);
  text::SaveVectorCache(*TestVectors(), dir + "/vectors.gwvc");
  auto predictor = MakePerceiverPredictor(SmallModel(dir, "vectors.gwvc"));
  EXPECT_EQ(predictor->Predict("the big house", Emotion::kAnger).size(), 3u);
}

TEST(LoadPredictorTest, SpecSelectsTheImplementation) {
  EXPECT_EQ(LoadPredictor("baseline")->name(), "lexical-baseline");
  EXPECT_EQ(ErrorId([] { LoadPredictor("/nonexistent/model"); }), "model.not_found");
  const std::string spec = DefaultModelSpec();
  EXPECT_TRUE(spec == "baseline" || std::filesystem::exists(spec + "/config.json"));
}

TEST(LoadPredictorTest, TheDefaultFileNamesTheDefaultPredictor) {
  const std::string dir = TempDir() + "/default";
  std::filesystem::create_directories(dir + "/trained");
  std::filesystem::create_directories(dir + "/untrained");
  testing::WriteBytes(dir + "/trained/config.json", R"({"trained": true})");
  testing::WriteBytes(dir + "/untrained/config.json", R"({"trained": false})");
  const std::string file = dir + "/default.json";
  testing::WriteBytes(file, R"({"predictor": "baseline", "why": "best on real annotation"})");
  EXPECT_EQ(DefaultModelSpecFrom(file), "baseline");
  testing::WriteBytes(file, "{\"predictor\": \"" + dir + "/trained\"}");
  EXPECT_EQ(DefaultModelSpecFrom(file), dir + "/trained");
  testing::WriteBytes(file, "{\"predictor\": \"" + dir + "/untrained\"}");
  EXPECT_EQ(ErrorId([&] { DefaultModelSpecFrom(file); }), "model.default");
  testing::WriteBytes(file, R"({"predictor": 3})");
  EXPECT_EQ(ErrorId([&] { DefaultModelSpecFrom(file); }), "model.default");
  testing::WriteBytes(file, "{");
  EXPECT_EQ(ErrorId([&] { DefaultModelSpecFrom(file); }), "model.default");
}

// Issue 10: finite weights whose forward pass overflows gave nan placements with exit 0; now the model is refused.
TEST(PerceiverPredictorTest, FiniteWeightsWhoseOutputsOverflowAreRefused) {
  const std::string dir = TempDir() + "/overflow";
  ModelConfig config;
  config.architecture = testing::SmallArchitecture(2, 1);
  config.word_embeddings.path = "absent/vectors.bin";
  PerceiverWeights weights = RandomWeights(config.architecture, 7);
  ForEachTensor(weights, config.architecture, [](const std::string&, const std::vector<int64_t>& shape, float* data) {
    if (shape.size() != 2) return;
    for (int64_t i = 0; i < shape[0] * shape[1]; ++i) data[i] = data[i] < 0 ? -3e38f : 3e38f;  // large but finite
  });
  SaveModelDirectory(dir, config, weights);
  auto predictor = MakePerceiverPredictor(LoadModelDirectory(dir), {.word_vectors = TestVectors()});
  const std::string error =
      gesture::testing::ErrorWhat([&] { predictor->Predict("The ball was huge", Emotion::kJoy); });
  EXPECT_EQ(error.substr(0, error.find(" is ")), "[gesture.model.nonfinite_output] " + dir +
                                                     "/model.safetensors: the model's placement probability for "
                                                     "word 0 ('The')");
  EXPECT_NE(error.find("its weights overflow in the forward pass; this model cannot be used"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace gesture::predictor
