// train::RunSweep on a small planted corpus with a stand-in training step (random weights), so the grid, the
// scoring, the timing and both tables run without libtorch.
#include "train/sweep.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/file_util.h"
#include "predictor/model_io.h"
#include "support/error_id.h"
#include "support/temp_dir.h"
#include "text/word_vectors.h"
#include "train/corpus_generator.h"

namespace gesture::train {
namespace {

namespace fs = std::filesystem;

// A base config.json with a small architecture whose word vectors (12 dims, a few words and the emotion labels)
// sit beside it.
std::string SmallBaseConfig(const std::string& dir) {
  predictor::ModelConfig config;
  auto& a = config.architecture;
  a.sentence_dim = 12;
  a.word_dim = 12;
  a.num_latents = 4;
  a.latent_dim = 8;
  a.cross_heads = 1;
  a.cross_head_dim = 8;
  a.self_heads = 2;
  a.fourier_bands = 2;
  a.ffn_width = 16;
  std::vector<std::string> words = {"the", "a", "and"};
  for (Emotion e : kAllEmotions) words.emplace_back(EmotionName(e));  // every emotion label needs a vector
  std::vector<float> values(words.size() * 12);
  for (size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>((i % 7)) / 7.0f - 0.5f;
  fs::create_directories(dir);
  text::SaveVectorCache(text::WordVectors(12, words, values), dir + "/vectors.gwvc");
  config.word_embeddings = {.format = "gwvc", .path = dir + "/vectors.gwvc"};
  predictor::SaveModelDirectory(dir, config, predictor::RandomWeights(a, 1));
  return dir + "/config.json";
}

struct TrainCall {
  int depth = 0, self_blocks = 0;
  std::string out_dir, description, positive_classes;
  int epochs = 0;
  double pause_ms = 0.0;
};

TEST(SweepTest, TrainsScoresAndTimesEveryConfigurationOfTheGrid) {
  const std::string dir = testing::TempDir("sweep");
  GeneratePlantedCorpus(dir + "/corpus", {.speakers = 3, .recordings_per_speaker = 4, .sentences_per_recording = 3});
  SweepParams params;
  params.data = dir + "/corpus";
  params.output_dir = dir + "/out";
  params.config = SmallBaseConfig(dir + "/base");
  params.depths = {1, 2};
  params.self_blocks = {0, 1};
  params.dataset.split.train_percent = 50;
  params.dataset.sentences.pause_s = 0.3;
  params.dataset.positive_classes = PositiveClasses::kIconic;
  params.train.epochs = 3;
  params.latency_words = 4;
  params.latency_runs = 3;
  std::vector<TrainCall> calls;
  const TrainFunction stand_in = [&](const std::vector<Sentence>& train, predictor::ModelConfig config,
                                     const FeatureExtractor& features, const std::string& out_dir,
                                     const TrainParams& tp) {
    EXPECT_FALSE(train.empty());
    EXPECT_EQ(features.vectors().dim(), 12);
    calls.push_back({config.architecture.depth, config.architecture.self_blocks_per_depth, out_dir, config.description,
                     tp.positive_classes, tp.epochs, config.sentences.pause_ms});
    predictor::SaveModelDirectory(out_dir, config, predictor::RandomWeights(config.architecture, tp.seed));
    TrainReport report;
    report.words_per_second = 1234.0;
    report.history.resize(2);
    return report;
  };
  std::ostringstream log;
  const SweepResult result = RunSweep(params, stand_in, log);

  ASSERT_EQ(calls.size(), 4u);
  ASSERT_EQ(result.rows.size(), 4u);
  const int want[4][2] = {{1, 0}, {1, 1}, {2, 0}, {2, 1}};
  for (size_t k = 0; k < 4; ++k) {
    const SweepRow& row = result.rows[k];
    EXPECT_EQ(row.depth, want[k][0]);
    EXPECT_EQ(row.self_blocks, want[k][1]);
    EXPECT_EQ(calls[k].depth, want[k][0]);
    EXPECT_EQ(calls[k].self_blocks, want[k][1]);
    const std::string name = "depth" + std::to_string(row.depth) + "_sa" + std::to_string(row.self_blocks);
    EXPECT_EQ(row.model_dir, params.output_dir + "/" + name);
    EXPECT_EQ(calls[k].out_dir, row.model_dir);
    EXPECT_EQ(calls[k].description, "gesture sweep: depth " + std::to_string(row.depth) + ", SA " +
                                        std::to_string(row.self_blocks) + " on " + params.data);
    EXPECT_EQ(calls[k].positive_classes, "iconic") << "the labels' classes, recorded in train_report.json";
    EXPECT_EQ(calls[k].epochs, 3);
    EXPECT_DOUBLE_EQ(calls[k].pause_ms, 300.0) << "inference cuts sentences as the data was";
    EXPECT_GT(row.gflops_per_word, 0.0);
    EXPECT_GT(row.latency_ms, 0.0);
    EXPECT_EQ(row.eval.name, row.model_dir);
    EXPECT_GT(row.eval.placement.count, 0);
    EXPECT_NE(log.str().find("== depth " + std::to_string(row.depth) + ", SA " + std::to_string(row.self_blocks) +
                             " -> " + row.model_dir + "\n" + SweepMarkdownLine(row)),
              std::string::npos)
        << log.str();
  }
  EXPECT_LT(result.rows[0].gflops_per_word, result.rows[3].gflops_per_word) << "deeper costs more";

  const std::string md = ReadFile(params.output_dir + "/sweep.md");
  EXPECT_EQ(md, result.Markdown());
  EXPECT_EQ(md.rfind("| depth | SA | acc |", 0), 0u) << md;
  EXPECT_NE(md.find("latency ms (4 words, 1 thread)"), std::string::npos) << md;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(params.output_dir + "/sweep.json"));
  EXPECT_EQ(j, result.ToJson());
  ASSERT_EQ(j.size(), 4u);
  EXPECT_EQ(j[3]["depth"], 2);
  EXPECT_EQ(j[3]["self_blocks"], 1);
  EXPECT_EQ(j[3]["latency_words"], 4);
  EXPECT_EQ(j[3]["train"]["words_per_second"], 1234.0);
  EXPECT_EQ(j[3]["eval"]["name"], params.output_dir + "/depth2_sa1");
}

TEST(SweepTest, MarkdownLineHasTheTableColumns) {
  SweepRow row;
  row.depth = 2;
  row.self_blocks = 4;
  row.gflops_per_word = 0.0123;
  row.latency_ms = 1.5;
  row.train.words_per_second = 999.6;
  row.train.history.resize(3);
  row.eval.placement.accuracy = 0.5;
  row.eval.placement.positive.f1 = 0.25;
  EXPECT_EQ(SweepMarkdownLine(row),
            "| 2 | 4 | 50.00 | 0.00 | 0.00 | 0.00 | 0.00 | 25.00 | 0.012 | 1.50 | 1000 | 3 |\n");
}

TEST(SweepTest, LatencyNeedsAWordAndARun) {
  const std::string dir = testing::TempDir("sweep");
  SmallBaseConfig(dir);
  const auto loaded = predictor::LoadModelDirectory(dir);
  EXPECT_GT(EngineLatencyMs(*loaded.model, 3, 2), 0.0);
  EXPECT_EQ(testing::ErrorWhat([&] { EngineLatencyMs(*loaded.model, 3, 0); }),
            "[gesture.sweep.params] latency_runs: latency needs at least 1 word and 1 run, got 3 and 0");
}

}  // namespace
}  // namespace gesture::train
