// The speed figures of a render: the --stats-json layout, the [stages] line, and BenchPipeline on a tiny job.
#include "pipeline/render_stats.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/file_util.h"
#include "pipeline/bench_pipeline.h"
#include "support/temp_dir.h"

namespace gesture::pipeline {
namespace {

namespace fs = std::filesystem;

RenderStats Example() {
  RenderStats s{.quality = "draft",
                .width = 640,
                .height = 480,
                .fps = 30.0,
                .video = true,
                .audio_seconds = 8.0,
                .wall_seconds = 2.0,
                .frames = 240};
  s.stages = {.speech = 0.1,
              .predict = 0.05,
              .setup = 0.2,
              .calibrate = 0.1,
              .schedule = 0.05,
              .simulate = 0.1,
              .render = 1.0,
              .readback = 0.1,
              .encode_wait = 0.05,
              .measure = 0.15,
              .output = 0.05,
              .other = 0.05,
              .encode = 0.7};
  return s;
}

TEST(RenderStatsTest, JsonLayout) {
  const nlohmann::ordered_json j = RenderStatsToJson(Example());
  EXPECT_EQ(j.at("format"), "gesture-render-stats");
  EXPECT_EQ(j.at("version"), 1);
  EXPECT_EQ(j.at("quality"), "draft");
  EXPECT_EQ(j.at("width"), 640);
  EXPECT_EQ(j.at("frames"), 240);
  EXPECT_DOUBLE_EQ(j.at("audio_seconds").get<double>(), 8.0);
  EXPECT_DOUBLE_EQ(j.at("wall_seconds").get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j.at("wall_per_audio").get<double>(), 0.25);
  // The stages in the order they run, encode (parallel) last; shares are of the wall time.
  std::vector<std::string> names;
  for (const auto& [name, value] : j.at("stages_seconds").items()) names.push_back(name);
  const std::vector<std::string> expected = {"speech",   "predict", "setup",    "calibrate",   "schedule",
                                             "simulate", "render",  "readback", "encode_wait", "measure",
                                             "output",   "other",   "encode"};
  EXPECT_EQ(names, expected);
  EXPECT_DOUBLE_EQ(j.at("stages_seconds").at("render").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j.at("stage_shares").at("render").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j.at("stage_shares").at("encode").get<double>(), 0.35);
  // Four decimals: no 0.30000000000000004 in the file.
  EXPECT_EQ(j.at("stages_seconds").at("predict").dump(), "0.05");
}

TEST(RenderStatsTest, StagesLineNamesEveryStage) {
  const std::string line = StagesLine(Example());
  EXPECT_EQ(line.rfind("[stages] wall 2.00 s for 8.00 s audio (0.25), 240 frames:", 0), 0u) << line;
  for (const auto& [name, seconds] : StageList(Example().stages)) {
    EXPECT_NE(line.find(" " + name + " "), std::string::npos) << name << " in " << line;
  }
  EXPECT_NE(line.find("render 1.00 (50%)"), std::string::npos) << line;
}

TEST(RenderStatsTest, WritesTheFileAtomically) {
  const std::string dir = testing::TempDir("render_stats");
  const std::string path = dir + "/stats.json";
  WriteRenderStats(path, Example());
  const nlohmann::json j = nlohmann::json::parse(ReadFile(path));
  EXPECT_EQ(j.at("frames"), 240);
  for (const auto& entry : fs::directory_iterator(dir)) EXPECT_EQ(entry.path().filename(), "stats.json");
  EXPECT_THROW(WriteRenderStats(dir + "/missing/stats.json", Example()), Error);
  fs::remove_all(dir);
}

// A tiny bench (draft only, 64x48, one short sentence): every stage that ran is timed, the stages on the job's
// thread add up to its wall time, and the temporary folder is gone afterwards.
TEST(RenderStatsTest, BenchPipelineTimesTheJobAndCleansUp) {
  const std::string dir = testing::TempDir("bench_pipeline");
  const PipelineBenchResult r = BenchPipeline({.text = "The huge wave crashed on the boat.",
                                               .model = "baseline",
                                               .qualities = {render::Quality::kDraft},
                                               .width = 64,
                                               .height = 48,
                                               .work_dir = dir + "/work"});
  ASSERT_EQ(r.runs.size(), 1u);
  const RenderStats& s = r.runs[0].stats;
  EXPECT_EQ(s.quality, "draft");
  EXPECT_GT(s.audio_seconds, 1.0);
  EXPECT_GT(s.frames, 30);
  for (const char* name :
       {"speech", "predict", "setup", "calibrate", "simulate", "render", "readback", "measure", "output", "encode"}) {
    double seconds = -1.0;
    for (const auto& [n, v] : StageList(s.stages))
      if (n == name) seconds = v;
    EXPECT_GT(seconds, 0.0) << name;
  }
  double serial = 0.0;
  for (const auto& [name, seconds] : StageList(s.stages)) serial += name == "encode" ? 0.0 : seconds;
  EXPECT_NEAR(serial, s.wall_seconds, 1e-6 + 1e-3 * s.wall_seconds);
  EXPECT_TRUE(fs::exists(dir + "/work/draft/timing.json")) << "a given work_dir is kept";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gesture::pipeline
