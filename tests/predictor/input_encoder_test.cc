// The "bert" sentence provider selected by a model's config.json, for inference (the predictor) and training
// (train::FeatureExtractor builds the same InputEncoder): h_s is the BERT folder's vector.
#include "predictor/input_encoder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "bert/bert_encoder.h"
#include "predictor/model_io.h"
#include "predictor/predictor.h"
#include "test_util.h"
#include "text/words.h"

namespace gesture::predictor {
namespace {

using testing::ErrorId;
using testing::TempDir;
using testing::TestVectors;

// tests/data/bert-tiny: a random 2-layer BERT of hidden size 32 (tests/bert/bert_reference.py).
const std::string kTinyBert = std::string(GESTURE_TEST_DATA) + "/bert-tiny";

ModelConfig BertConfig(const std::string& path, int sentence_dim = 32) {
  ModelConfig config;
  config.architecture = testing::SmallArchitecture(1, 1);
  config.architecture.sentence_dim = sentence_dim;
  config.sentence_embeddings.type = "bert";
  config.sentence_embeddings.path = path;
  return config;
}

TEST(InputEncoderTest, BertProviderGivesTheFolderVectors) {
  const InputEncoder inputs(BertConfig(kTinyBert), "", TestVectors());
  const bert::BertSentenceEncoder direct(kTinyBert);
  const std::string text = "The ball was huge.";
  const auto words = text::SplitWords(text);
  std::vector<float> h_s(32), e_n(words.size() * 100), want(32);
  inputs.Encode(text, words, Emotion::kJoy, h_s, e_n);
  direct.Encode(text, want);
  EXPECT_EQ(h_s, want);
}

TEST(InputEncoderTest, BertConfigRoundTripsAndIsChecked) {
  const ModelConfig config = BertConfig("sbert/all-MiniLM-L6-v2");
  const ModelConfig back = ParseModelConfig(ModelConfigToJson(config), "config.json");
  EXPECT_EQ(back.sentence_embeddings.type, "bert");
  EXPECT_EQ(back.sentence_embeddings.path, "sbert/all-MiniLM-L6-v2");
  nlohmann::json j = ModelConfigToJson(config);
  j["embeddings"]["sentence"].erase("path");
  try {
    ParseModelConfig(j, "config.json");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().field, "embeddings.sentence.path");
  }
  // The architecture's sentence_dim must be the BERT hidden size.
  EXPECT_EQ(ErrorId([] { InputEncoder(BertConfig(kTinyBert, 384), "", TestVectors()); }), "model.config");
  EXPECT_EQ(ErrorId([] { InputEncoder(BertConfig("/nonexistent/bert"), "", TestVectors()); }), "bert.folder");
}

TEST(InputEncoderTest, PredictorRunsOnABertFolderRelativeToTheModelDirectory) {
  const std::string dir = TempDir() + "/m";
  std::filesystem::create_directories(dir);
  std::filesystem::copy(kTinyBert, dir + "/sbert", std::filesystem::copy_options::recursive);
  const ModelConfig config = BertConfig("sbert");
  SaveModelDirectory(dir, config, RandomWeights(config.architecture, 3));
  auto predictor = MakePerceiverPredictor(LoadModelDirectory(dir), {.word_vectors = TestVectors()});
  const auto a = predictor->Predict("The ball was huge.", Emotion::kNeutral);
  const auto b = predictor->Predict("The huge ball was.", Emotion::kNeutral);
  ASSERT_EQ(a.size(), 4u);
  // Same words, another order: only h_s differs (the word inputs are order-free per word), so BERT is in use.
  EXPECT_NE(a[0].placement_probability, b[0].placement_probability);
}

}  // namespace
}  // namespace gesture::predictor
