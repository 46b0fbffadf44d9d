// libtorch trainer: torch forward (per word and sentence-grouped) == Eigen forward on the same weights, the
// training initialisation, the device check, export/load round trip, and the planted-rule corpus learned well
// above the majority class (label "torch"; the paper-configuration learning test is also labelled "slow").
#include "train/trainer.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "predictor/model_io.h"
#include "predictor/predictor.h"
#include "text/sentence_encoder.h"
#include "text/word_vectors.h"
#include "train/corpus_generator.h"
#include "train/evaluation.h"
#include "train/torch_allocator.h"

namespace gesture::train {
namespace {

namespace fs = std::filesystem;

constexpr int kPaperTestEpochs = 4;

std::shared_ptr<const text::WordVectors> CorpusVectors(int dim);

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

predictor::PerceiverWeights TrainingInitialWeightsForTest(const predictor::ArchitectureConfig& arch, uint64_t seed) {
  return TrainingInitialWeights(arch, seed);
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

// The trainer's sentence-grouped forward (sentence work shared, first-layer softmax merged per word) equals the
// engine's reference forward on the rows (h_s, e_n): depth 2 (later layers take the gathered sentence keys),
// one and two cross-attention heads, sentences of 1 to 4 words.
TEST(TorchTrainerTest, SentenceGroupedForwardMatchesEigenForward) {
  for (int cross_heads : {1, 2}) {
    auto arch = SmallArch();
    arch.cross_heads = cross_heads;
    arch.cross_head_dim = 32 / cross_heads;
    const auto weights = TrainingInitialWeightsForTest(arch, 5);
    const predictor::PerceiverModel model(arch, weights);
    const std::vector<int64_t> sentence_of = {0, 1, 1, 2, 2, 2, 2};
    const predictor::Matrix sentences = predictor::Matrix::Random(3, arch.sentence_dim) * 0.5f;
    const predictor::Matrix words = predictor::Matrix::Random(7, arch.word_dim) * 0.5f;
    predictor::Matrix rows(7, arch.input_tokens());
    for (int w = 0; w < 7; ++w) rows.row(w) << sentences.row(sentence_of[static_cast<size_t>(w)]), words.row(w);
    const auto grouped = TorchForwardSentences(arch, weights, sentences, words, sentence_of);
    const auto eigen = predictor::ReferenceForward(model, rows);
    for (int r = 0; r < 7; ++r)
      for (int c = 0; c < 2; ++c) EXPECT_NEAR(grouped(r, c), eigen(r, c), 1e-4) << cross_heads << ":" << r << "," << c;
  }
  // the paper's selected configuration, two sentences of 1 and 2 words
  const predictor::ArchitectureConfig paper;
  const auto pw = TrainingInitialWeightsForTest(paper, 3);
  const predictor::PerceiverModel pm(paper, pw);
  const predictor::Matrix sentences = predictor::Matrix::Random(2, paper.sentence_dim) * 0.05f;
  const predictor::Matrix words = predictor::Matrix::Random(3, paper.word_dim) * 0.3f;
  const std::vector<int64_t> sentence_of = {0, 1, 1};
  predictor::Matrix rows(3, paper.input_tokens());
  for (int w = 0; w < 3; ++w) rows.row(w) << sentences.row(sentence_of[static_cast<size_t>(w)]), words.row(w);
  const auto t = TorchForwardSentences(paper, pw, sentences, words, sentence_of);
  const auto e = predictor::ReferenceForward(pm, rows);
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(t(r, 0), e(r, 0), 1e-4) << r;
    EXPECT_NEAR(t(r, 1), e(r, 1), 1e-4) << r;
  }
}

// The trainer's own kernels (oneDNN sgemm for the linears and the per-head products, with hand-written backward
// passes, where the build has oneDNN) give the same loss gradients as libtorch's linear/matmul autograd: depth 2
// (later layers use the plain attention), one and two cross heads, and the paper's configuration.
TEST(TorchTrainerTest, KernelGradientsMatchLibtorchGradients) {
  const std::vector<int64_t> sentence_of = {0, 1, 1, 2, 2, 2, 2};
  const std::vector<float> placement = {1, 0, 1, 0, 0, 1, 0}, intensity = {0.9f, 0.1f, 0.5f, 0.2f, 0.3f, 0.8f, 0.0f};
  for (int cross_heads : {1, 2}) {
    auto arch = SmallArch();
    arch.cross_heads = cross_heads;
    arch.cross_head_dim = 32 / cross_heads;
    const auto weights = TrainingInitialWeightsForTest(arch, 7);
    const predictor::Matrix sentences = predictor::Matrix::Random(3, arch.sentence_dim) * 0.5f;
    const predictor::Matrix words = predictor::Matrix::Random(7, arch.word_dim) * 0.5f;
    const auto c = CompareTorchKernelGradients(arch, weights, sentences, words, sentence_of, placement, intensity);
    EXPECT_GT(c.max_gradient, 1e-3) << cross_heads;
    EXPECT_LT(c.relative_max_difference, 1e-4) << cross_heads << " (oneDNN kernels: " << c.has_dnnl << ")";
  }
  const predictor::ArchitectureConfig paper;
  const auto pw = TrainingInitialWeightsForTest(paper, 3);
  const predictor::Matrix sentences = predictor::Matrix::Random(3, paper.sentence_dim) * 0.05f;
  const predictor::Matrix words = predictor::Matrix::Random(7, paper.word_dim) * 0.3f;
  const auto c = CompareTorchKernelGradients(paper, pw, sentences, words, sentence_of, placement, intensity);
  EXPECT_GT(c.max_gradient, 1e-3);
  EXPECT_LT(c.relative_max_difference, 1e-4) << "oneDNN kernels: " << c.has_dnnl;
}

// Training steps inside a caching-allocator scope take their activation blocks from the cache after the first
// step (the trainer's own scope nests in the outer one); a new scope starts with fresh counters.
TEST(TorchTrainerTest, CachingAllocatorReusesTrainingBlocks) {
  predictor::ArchitectureConfig arch = SmallArch();
  arch.num_latents = 32;
  arch.latent_dim = 64;
  arch.cross_head_dim = 64;
  arch.ffn_width = 256;  // FFN hidden blocks of 16 x 32 x 256 floats (512 KiB), above the cached size
  {
    const ScopedCachingCpuAllocator scope;
    EXPECT_EQ(ScopedCachingCpuAllocator::cache_hits(), 0u);
    MeasureTrainingThroughput(arch, 16, 3, 1, 4);
    EXPECT_GT(ScopedCachingCpuAllocator::cache_misses(), 0u);
    EXPECT_GT(ScopedCachingCpuAllocator::cache_hits(), ScopedCachingCpuAllocator::cache_misses());
  }
  const ScopedCachingCpuAllocator again;
  EXPECT_EQ(ScopedCachingCpuAllocator::cache_hits(), 0u);
  EXPECT_EQ(ScopedCachingCpuAllocator::cache_misses(), 0u);
}

// The training initialisation makes the first cross-attention position-selective: latent n's highest score is
// at its input position t(n) (spread over all 484 tokens, word positions included) and takes most of the
// weight, half the latents on the 100 word positions, where predictor::RandomWeights leaves it near uniform
// (max weight ~1/200).
TEST(TorchTrainerTest, TrainingInitialisationAttendsToSpreadPositions) {
  const predictor::ArchitectureConfig a;
  auto max_weight_and_hits = [&](const predictor::PerceiverWeights& w) {
    const predictor::PerceiverModel model(a, w);
    const auto& x = w.layers[0].cross_attn;
    const int m = a.input_tokens(), c = a.token_dim();
    predictor::Matrix tokens(m, c);
    tokens.col(0).setZero();
    tokens.rightCols(c - 1) = model.position_features();
    predictor::Matrix keys(m, a.cross_inner());
    for (int t = 0; t < m; ++t) {
      const float mean = tokens.row(t).mean();
      const float var = (tokens.row(t).array() - mean).square().mean();
      const predictor::RowVector n =
          ((tokens.row(t).array() - mean) / std::sqrt(var + 1e-5f) * x.norm_inputs.weight.array() +
           x.norm_inputs.bias.array())
              .matrix();
      keys.row(t) = n * x.k_proj.weight.transpose() + x.k_proj.bias;
    }
    const predictor::Matrix scores = model.first_queries() * keys.transpose();  // [N x M], scaled
    double max_weight = 0.0;
    int hits = 0, word_latents = 0;
    for (int n = 0; n < a.num_latents; ++n) {
      Eigen::Index best = 0;
      const float top = scores.row(n).maxCoeff(&best);
      const double sum = (scores.row(n).array() - top).exp().sum();
      max_weight += 1.0 / sum / a.num_latents;
      // the first half of the latents on the word positions, the rest on the sentence positions
      const int half = a.num_latents / 2;
      const int want = n < half
                           ? a.sentence_dim + static_cast<int>(std::lround(double(n) * (a.word_dim - 1) / (half - 1)))
                           : static_cast<int>(std::lround(double(n - half) * (a.sentence_dim - 1) / (half - 1)));
      hits += best == want;
      word_latents += best >= a.sentence_dim;
    }
    return std::make_tuple(max_weight, hits, word_latents);
  };
  const auto [random_max, random_hits, random_words] = max_weight_and_hits(predictor::RandomWeights(a, 1));
  const auto [init_max, init_hits, init_words] = max_weight_and_hits(TrainingInitialWeightsForTest(a, 1));
  EXPECT_LT(random_max, 0.02);
  EXPECT_GT(init_max, 0.5);
  EXPECT_GE(init_hits, a.num_latents * 9 / 10);
  EXPECT_EQ(init_words, a.num_latents / 2);  // word_share 0.5; a uniform attention weighs words 100/484
  EXPECT_LT(random_words, a.num_latents / 2);
  (void)random_hits;
  (void)random_words;
}

TEST(TorchTrainerTest, CudaDeviceNeedsACudaLibtorch) {
  auto expect_device_error = [](const std::string& device) {
    std::vector<Sentence> none;
    predictor::ModelConfig config;
    config.architecture = SmallArch();
    const FeatureExtractor features(config.architecture, CorpusVectors(config.architecture.word_dim),
                                    std::make_shared<const text::ProjectedWordVectorEncoder>(
                                        CorpusVectors(config.architecture.word_dim),
                                        text::ProjectedEncoderParams{.dim = config.architecture.sentence_dim}));
    TrainParams tp;
    tp.device = device;
    try {
      TrainModel(none, config, features, "/nonexistent", tp);
      ADD_FAILURE() << "no error for device " << device;
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "train.device") << e.what();
      EXPECT_NE(std::string(e.what()).find(device), std::string::npos) << e.what();
    }
  };
  expect_device_error("tpu");
  if (TorchCudaAvailable()) GTEST_SKIP() << "this libtorch has CUDA: the error path does not apply";
  expect_device_error("cuda");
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
    const auto at = std::find(planted.begin(), planted.end(), words[i]);
    if (is_emotion) values[i * static_cast<size_t>(dim) + 1] += high ? 1.0f : -1.0f;
    else values[i * static_cast<size_t>(dim)] += is_planted ? 1.0f : -1.0f;
    // the arousal rule's "always" words share a third direction
    if (is_planted && IsAlwaysPlantedWord(static_cast<size_t>(at - planted.begin())))
      values[i * static_cast<size_t>(dim) + 2] += 1.0f;
  }
  return std::make_shared<const text::WordVectors>(dim, words, values);
}

// A planted corpus of `speakers` x 16 recordings x 6 sentences (30% planted words) under `root`/corpus, loaded.
Beat2Dataset PlantedDataset(const fs::path& root, int speakers, PlantedRuleKind rule) {
  CorpusParams cp;
  cp.speakers = speakers;
  cp.recordings_per_speaker = 16;
  cp.sentences_per_recording = 6;
  cp.planted_rate = 0.3;
  cp.rule = rule;
  GeneratePlantedCorpus((root / "corpus").string(), cp);
  return LoadBeat2Dataset((root / "corpus").string());
}

// The test word vectors (CorpusVectors) saved into `model_dir` and named by `config`.
void UseCorpusVectors(predictor::ModelConfig& config, const fs::path& model_dir) {
  fs::create_directories(model_dir);
  text::SaveVectorCache(*CorpusVectors(config.architecture.word_dim), (model_dir / "vectors.gwvc").string());
  config.word_embeddings = {.format = "gwvc", .path = "vectors.gwvc"};
}

TEST(TorchTrainerTest, LearnsPlantedRuleAndRoundTripsThroughTheEngine) {
  const fs::path root = fs::temp_directory_path() / ("gesture_torch_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const auto data = PlantedDataset(root, 3, PlantedRuleKind::kGated);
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
  const fs::path model_dir = root / "model";
  UseCorpusVectors(config, model_dir);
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
  EXPECT_GT(model_result.placement.accuracy, majority.placement.accuracy + 0.03)
      << MarkdownTable({model_result, majority});
  EXPECT_GT(model_result.placement.macro.f1, majority.placement.macro.f1 + 0.25);
  fs::remove_all(root);
}

// The paper's selected configuration (128 x 256 latents, 1 cross head, 8 self heads, depth 1, SA 1; 384 sentence
// + 100 word tokens) learns the arousal rule from a small corpus in a few epochs: with predictor::RandomWeights
// and class weighting (docs/training.md#why-the-paper-configuration-did-not-learn) it stays at the majority
// class. Labels "torch" and "slow" (minutes on 2 cores).
TEST(TorchTrainerTest, PaperConfigurationLearnsTheArousalRule) {
  const fs::path root = fs::temp_directory_path() / ("gesture_torch_paper_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const auto data = PlantedDataset(root, 2, PlantedRuleKind::kArousal);
  ASSERT_TRUE(data.issues.empty());

  predictor::ModelConfig config;  // the paper's selected configuration
  const fs::path model_dir = root / "model";
  UseCorpusVectors(config, model_dir);
  const FeatureExtractor features(config, model_dir.string());
  TrainParams tp;
  tp.epochs = kPaperTestEpochs;
  tp.patience = kPaperTestEpochs;
  tp.batch_words = 16;
  tp.learning_rate = 1e-3;
  tp.warmup_steps = 20;
  tp.schedule = "constant";
  tp.progress = false;
  tp.threads = 1;  // a 1-thread run is not stalled by other jobs on a shared machine
  const auto report = TrainModel(data.train, config, features, model_dir.string(), tp);
  auto predictor = predictor::LoadPerceiverPredictor(model_dir.string());
  const auto model_result = EvaluatePredictor(*predictor, data.test, "paper config");
  const auto majority = EvaluateMajority(data.train, data.test);
  // the majority class has positive F1 0
  EXPECT_GT(model_result.placement.positive.f1, 0.5) << MarkdownTable({model_result, majority});
  EXPECT_GT(model_result.placement.macro.f1, majority.placement.macro.f1 + 0.2);
  EXPECT_GT(report.validation_f1_at_threshold, 0.5);
  EXPECT_GT(report.placement_threshold, 0.0);
  EXPECT_LT(report.placement_threshold, 1.0);
  const auto loaded = predictor::LoadModelDirectory(model_dir.string());
  EXPECT_DOUBLE_EQ(loaded.config.placement_threshold, report.placement_threshold);
  fs::remove_all(root);
}

}  // namespace
}  // namespace gesture::train
