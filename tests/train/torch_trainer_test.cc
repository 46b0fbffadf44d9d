// libtorch trainer: torch forward == Eigen forward on the same weights, export/load round trip, and the
// planted-rule corpus learned well above the majority class (label "torch").
#include "train/trainer.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "predictor/model_io.h"
#include "predictor/predictor.h"
#include "text/sentence_encoder.h"
#include "text/word_vectors.h"
#include "train/corpus_generator.h"
#include "train/evaluation.h"

namespace gesture::train {
namespace {

namespace fs = std::filesystem;

predictor::ArchitectureConfig SmallArch() {
  predictor::ArchitectureConfig a;
  a.sentence_dim = 12;
  a.word_dim = 12;
  a.num_latents = 8;
  a.latent_dim = 32;
  a.cross_heads = 1;
  a.cross_head_dim = 32;
  a.self_heads = 4;
  a.depth = 2;
  a.self_blocks_per_depth = 2;
  a.fourier_bands = 6;
  a.ffn_width = 64;
  return a;
}

TEST(TorchTrainerTest, TorchForwardMatchesEigenForward) {
  const auto arch = SmallArch();
  const auto weights = predictor::RandomWeights(arch, 42);
  const predictor::PerceiverModel model(arch, weights);
  predictor::Matrix inputs = predictor::Matrix::Random(5, arch.input_tokens());
  const auto torch_out = TorchForward(arch, weights, inputs);
  const auto eigen_out = predictor::ReferenceForward(model, inputs);
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 2; ++c) EXPECT_NEAR(torch_out(r, c), eigen_out(r, c), 1e-4) << r << "," << c;
  // and the paper's selected configuration (128 x 256, 8 self heads) on one word
  const predictor::ArchitectureConfig paper;
  const auto pw = predictor::RandomWeights(paper, 3);
  const predictor::PerceiverModel pm(paper, pw);
  predictor::Matrix one = predictor::Matrix::Random(1, paper.input_tokens()) * 0.3f;
  const auto t = TorchForward(paper, pw, one), e = predictor::ReferenceForward(pm, one);
  EXPECT_NEAR(t(0, 0), e(0, 0), 1e-4);
  EXPECT_NEAR(t(0, 1), e(0, 1), 1e-4);
}

// Vectors for the corpus vocabulary and the emotion names, saved beside the model: random, plus one direction
// that planted words share (as depictive words cluster in real embeddings) and one for high-arousal emotions, so
// the rule is learnable from a few thousand words.
std::shared_ptr<const text::WordVectors> CorpusVectors(int dim) {
  std::vector<std::string> words = PlantedWords();
  for (const auto& w : FillerWords()) words.push_back(w);
  for (Emotion e : kAllEmotions) words.emplace_back(EmotionName(e));
  std::sort(words.begin(), words.end());
  words.erase(std::unique(words.begin(), words.end()), words.end());
  std::vector<float> values(words.size() * static_cast<size_t>(dim));
  uint64_t s = 99;
  for (auto& v : values) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    v = 0.5f * (static_cast<float>((s >> 40) & 0xFFFF) / 65535.0f - 0.5f);
  }
  const auto& planted = PlantedWords();
  for (size_t i = 0; i < words.size(); ++i) {
    const bool is_planted = std::find(planted.begin(), planted.end(), words[i]) != planted.end();
    bool is_emotion = false;
    for (Emotion e : kAllEmotions) is_emotion = is_emotion || words[i] == EmotionName(e);
    const bool high = words[i] == "anger" || words[i] == "fear" || words[i] == "joy" || words[i] == "surprise";
    if (is_emotion) values[i * static_cast<size_t>(dim) + 1] += high ? 1.0f : -1.0f;
    else values[i * static_cast<size_t>(dim)] += is_planted ? 1.0f : -1.0f;
  }
  return std::make_shared<const text::WordVectors>(dim, words, values);
}

TEST(TorchTrainerTest, LearnsPlantedRuleAndRoundTripsThroughTheEngine) {
  const fs::path root = fs::temp_directory_path() / ("gesture_torch_" + std::to_string(::getpid()));
  fs::remove_all(root);
  CorpusParams cp;
  cp.speakers = 3;
  cp.recordings_per_speaker = 16;
  cp.sentences_per_recording = 6;
  cp.planted_rate = 0.3;
  GeneratePlantedCorpus((root / "corpus").string(), cp);
  const auto data = LoadBeat2Dataset((root / "corpus").string());
  ASSERT_TRUE(data.issues.empty());

  // A small model whose word tokens are most of the input (sentence_dim 4): with the paper's 384 sentence
  // tokens against 100 word tokens the word signal is diluted and takes far longer to learn (docs/training.md).
  predictor::ModelConfig config;
  config.architecture = SmallArch();
  config.architecture.sentence_dim = 4;
  config.architecture.cross_heads = 4;
  config.architecture.cross_head_dim = 16;
  config.architecture.fourier_bands = 4;
  config.architecture.max_frequency = 32.0;
  config.architecture.depth = 1;
  config.architecture.self_blocks_per_depth = 1;
  const auto vectors = CorpusVectors(config.architecture.word_dim);
  const fs::path model_dir = root / "model";
  fs::create_directories(model_dir);
  text::SaveVectorCache(*vectors, (model_dir / "vectors.gwvc").string());
  config.word_embeddings = {.format = "gwvc", .path = "vectors.gwvc"};
  const FeatureExtractor features(config, model_dir.string());

  TrainParams tp;
  tp.epochs = 20;
  tp.patience = 20;
  tp.batch_words = 32;
  tp.learning_rate = 3e-3;
  tp.progress = false;
  tp.threads = 1;  // small ops: more threads only add OpenMP overhead on a shared machine
  const auto report = TrainModel(data.train, config, features, model_dir.string(), tp);
  EXPECT_GT(report.train_words, 500);
  EXPECT_GT(report.validation_words, 0);
  EXPECT_GT(report.words_per_second, 0.0);

  // export/load round trip: the engine's forward on the exported weights equals torch's on the same weights
  const auto loaded = predictor::LoadModelDirectory(model_dir.string());
  EXPECT_TRUE(loaded.config.trained);
  predictor::Matrix inputs = predictor::Matrix::Random(3, config.architecture.input_tokens());
  const auto e = predictor::ReferenceForward(*loaded.model, inputs);
  const auto t = TorchForward(config.architecture, loaded.model->weights(), inputs);
  for (int r = 0; r < 3; ++r) EXPECT_NEAR(e(r, 0), t(r, 0), 1e-4);

  // the planted rule is learned: well above the majority class on the test split, through the Predictor path
  auto predictor = predictor::LoadPerceiverPredictor(model_dir.string());
  const auto model_result = EvaluatePredictor(*predictor, data.test, "model");
  const auto majority = EvaluateMajority(data.train, data.test);
  EXPECT_GT(model_result.placement.positive.f1, 0.6) << MarkdownTable({model_result, majority});
  EXPECT_GT(model_result.placement.accuracy, majority.placement.accuracy + 0.03) << MarkdownTable({model_result, majority});
  EXPECT_GT(model_result.placement.macro.f1, majority.placement.macro.f1 + 0.25);
  fs::remove_all(root);
}

}  // namespace
}  // namespace gesture::train
