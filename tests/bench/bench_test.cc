#include "bench/bench.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "bench/predictor_bench.h"
#include "bench/startup_bench.h"
#include "core/file_util.h"
#include "predictor/perceiver.h"
#include "support/error_id.h"
#include "support/temp_dir.h"

namespace gesture::bench {
namespace {

predictor::ArchitectureConfig Tiny() {
  predictor::ArchitectureConfig a;
  a.sentence_dim = 12;
  a.word_dim = 6;
  a.num_latents = 4;
  a.latent_dim = 8;
  a.cross_head_dim = 8;
  a.self_heads = 2;
  a.fourier_bands = 2;
  a.ffn_width = 16;
  return a;
}

BenchParams TinyParams() {
  BenchParams p;
  p.arch = Tiny();
  p.words = {3};
  p.threads = {1, 2};
  p.grid_words = 3;
  p.grid_depths = {1, 2};
  p.grid_blocks = {1};
  p.reference_words = 3;
  p.repeats = 1;
  p.warmup = 0;
  p.gemm_size = 32;
  p.torch = false;
  return p;
}

TEST(BenchTest, PaperTableIHoldsThePapersGflops) {
  const auto& rows = PaperTableI();
  ASSERT_EQ(rows.size(), 8u);
  auto find = [&](int depth, int blocks) {
    for (const auto& r : rows)
      if (r.depth == depth && r.blocks == blocks) return r;
    ADD_FAILURE() << "no row " << depth << " " << blocks;
    return PaperTableRow{};
  };
  EXPECT_DOUBLE_EQ(find(1, 1).gflops, 0.55);
  EXPECT_DOUBLE_EQ(find(1, 1).latency_ms, 1.16);
  EXPECT_DOUBLE_EQ(find(1, 8).gflops, 2.90);
  EXPECT_DOUBLE_EQ(find(2, 8).gflops, 5.79);
  EXPECT_DOUBLE_EQ(find(2, 1).gflops, 1.09);
}

// The bench's FLOP figures are CountFlops(...).model: 0.482 GFLOP/word for the paper's configuration, 2.01 for
// depth 1 with 8 self-attention blocks (docs/predictor.md compares them with Table I).
TEST(BenchTest, ModelFlopsOfThePaperGrid) {
  predictor::ArchitectureConfig a;
  EXPECT_NEAR(predictor::CountFlops(a, 20).model / 1e9, 0.482, 0.0005);
  a.self_blocks_per_depth = 8;
  EXPECT_NEAR(predictor::CountFlops(a, 20).model / 1e9, 2.009, 0.0005);
}

TEST(BenchTest, TinyPredictorSectionHasTheDocumentedLayout) {
  RegisterBuiltinSections();
  std::ostringstream table;
  const nlohmann::json j = RunBench(TinyParams(), {"predictor"}, table);
  EXPECT_EQ(j.at("format"), "gesture-bench");
  EXPECT_EQ(j.at("version"), 1);
  ASSERT_TRUE(j.at("machine").contains("load_average_start"));
  ASSERT_EQ(j.at("sections").size(), 1u);
  const auto& p = j.at("sections").at("predictor");
  ASSERT_EQ(p.at("selected").size(), 2u);  // 1 length x 2 thread counts
  for (const auto& t : p.at("selected")) {
    EXPECT_EQ(t.at("words"), 3);
    EXPECT_GT(t.at("median_ms").get<double>(), 0.0);
    EXPECT_TRUE(std::isfinite(t.at("model_gflops_per_s").get<double>()));
  }
  ASSERT_EQ(p.at("scaling").size(), 1u);
  EXPECT_EQ(p.at("scaling")[0].at("to_threads"), 2);
  ASSERT_EQ(p.at("grid").size(), 2u);
  EXPECT_DOUBLE_EQ(p.at("grid")[0].at("paper_gflops").get<double>(), 0.55);
  EXPECT_DOUBLE_EQ(p.at("grid")[1].at("paper_gflops").get<double>(), 1.09);
  EXPECT_NEAR(p.at("model_gflop_per_word").get<double>(), predictor::CountFlops(Tiny(), 3).model / 1e9, 1e-12);
  // the peak is measured in the same run: Eigen always, OpenBLAS when built in
  bool eigen = false;
  for (const auto& s : p.at("sgemm")) eigen = eigen || (s.at("library") == "eigen" && s.at("available") == true);
  EXPECT_TRUE(eigen);
  EXPECT_GT(p.at("percent_of_peak").at("percent_of_peak").get<double>(), 0.0);
  EXPECT_EQ(p.at("torch").at("available").is_boolean(), true);
  // the table names every figure
  for (const char* label : {"GFLOP/s", "Thread scaling", "sgemm", "Table I grid", "% of the peak"})
    EXPECT_NE(table.str().find(label), std::string::npos) << label << "\n" << table.str();
}

TEST(BenchTest, UnknownSectionIsRefusedWithTheSectionNames) {
  RegisterBuiltinSections();
  std::ostringstream table;
  EXPECT_EQ(gesture::testing::ErrorId([&] { RunBench(TinyParams(), {"predictr"}, table); }), "bench.section");
}

TEST(BenchTest, AnotherModuleCanRegisterASection) {
  RegisterBuiltinSections();
  int runs = 0;
  RegisterSection({"extra-test", "extra: a test section", [&](const BenchParams& p, std::ostream& out) {
                     ++runs;
                     out << "extra figures\n";
                     return nlohmann::json{{"repeats", p.repeats}};
                   }});
  std::ostringstream table;
  const nlohmann::json j = RunBench(TinyParams(), {"extra-test"}, table);
  EXPECT_EQ(runs, 1);
  EXPECT_EQ(j.at("sections").at("extra-test").at("repeats"), 1);
  EXPECT_NE(table.str().find("== extra-test =="), std::string::npos);
}

TEST(BenchTest, JsonIsWrittenAndReadsBack) {
  const std::string dir = gesture::testing::TempDir("bench");
  const nlohmann::json j = {{"format", "gesture-bench"}, {"sections", {{"x", 1}}}};
  WriteBenchJson(j, dir + "/b.json");
  EXPECT_EQ(nlohmann::json::parse(ReadFile(dir + "/b.json")), j);
}

TEST(BenchTest, ForwardTimingCountsModelFlops) {
  const auto a = Tiny();
  const predictor::PerceiverModel model(a, predictor::RandomWeights(a, 3));
  const ForwardTiming t = TimeForward(model, 5, 1, 0, 2, 1);
  EXPECT_EQ(t.words, 5);
  EXPECT_NEAR(t.model_gflops, predictor::CountFlops(a, 5).model * 5 / (t.median_ms * 1e-3) / 1e9,
              1e-9 * t.model_gflops);
  EXPECT_EQ(gesture::testing::ErrorId([&] { TimeForward(model, 0, 1, 0, 1, 1); }), "bench.params");
}

TEST(BenchTest, SentenceInputsShareTheSentenceEmbedding) {
  const auto a = Tiny();
  const auto x = RandomSentenceInputs(a, 4, 9);
  ASSERT_EQ(x.rows(), 4);
  ASSERT_EQ(x.cols(), a.input_tokens());
  for (int w = 1; w < 4; ++w) EXPECT_EQ(x.row(w).head(a.sentence_dim), x.row(0).head(a.sentence_dim));
  EXPECT_NE(x(1, a.sentence_dim), x(0, a.sentence_dim));
}

TEST(BenchTest, ProcessTimingReportsExitStatus) {
  EXPECT_EQ(TimeProcess("/bin/true", {}, 2).exit_status, 0);
  EXPECT_EQ(TimeProcess("/bin/sh", {"-c", "exit 3"}, 1).exit_status, 3);
  EXPECT_EQ(TimeProcess("/bin/true", {}, 2).samples_ms.size(), 2u);
}

TEST(BenchTest, StartupOfTheBaselineHasNoWordVectors) {
  const StartupTiming t = TimeStartup("baseline", "The ball was huge!", "joy");
  EXPECT_EQ(t.model, "baseline");
  EXPECT_EQ(t.word_vectors_ms, 0.0);
  EXPECT_GE(t.total_ms, t.first_predict_ms);
}

}  // namespace
}  // namespace gesture::bench
