// gesture batch end to end (the real CLI, shipped robot, library and lexical baseline): three shards plus a merge
// give the same report as one run; resume skips complete items; a failing item does not stop the others. And the
// render job each item becomes.
#include "batch/run_batch.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>

#include "core/file_util.h"
#include "core/subprocess.h"
#include "support/gesture_cli.h"
#include "support/temp_dir.h"

namespace gesture {
namespace {

namespace fs = std::filesystem;

using testing::Gesture;

nlohmann::json ReadJson(const fs::path& path) { return nlohmann::json::parse(ReadFile(path.string())); }

// Six short drafts at 160x120 with the baseline predictor; the last one without video.
std::string SixItems() {
  const char* items[][2] = {{"wave", "The huge wave crashed on the tiny boat."},
                            {"calm", "I never saw such a huge calm sea."},
                            {"storm", "Then the storm broke!"},
                            {"rain", "I hate this cold rain."},
                            {"dark", "It was very dark outside."},
                            {"sun", "Finally the huge sun came out over the sea."}};
  const char* emotions[] = {"surprise", "neutral", "anger", "disgust", "fear", "joy"};
  std::string m = "# six drafts for the batch tests\n";
  for (int i = 0; i < 6; ++i) {
    m += std::string("{\"id\": \"") + items[i][0] + "\", \"text\": \"" + items[i][1] + "\", \"emotion\": \"" +
         emotions[i] + "\", \"model\": \"baseline\", \"quality\": \"draft\", \"size\": \"160x120\"" +
         (i == 5 ? ", \"video\": false" : "") + "}\n";
    if (i == 2) m += "\n";
  }
  return m;
}

// The report without what differs between runs of the same work: wall times and where the parts came from.
nlohmann::json Comparable(nlohmann::json report) {
  for (auto& item : report["items"]) item.erase("wall_s");
  report["totals"].erase("wall_s");
  return {{"items", report["items"]},
          {"totals", report["totals"]},
          {"manifest_items", report["manifest_items"]},
          {"manifest_fingerprint", report["manifest_fingerprint"]}};
}

// Every setting of a manifest line reaches the item's render job.
TEST(ItemJobTest, CarriesTheItemsSettings) {
  const batch::Manifest m = batch::ParseManifest(
      "{\"id\": \"a\", \"text\": \"Hi there.\", \"emotion\": \"happiness\"}\n"
      "{\"id\": \"b\", \"text\": \"Go.\", \"emotion\": \"anger\", \"model\": \"baseline\", \"quality\": \"draft\","
      " \"size\": \"160x120\", \"camera\": \"front\", \"fps\": 25, \"lead_ms\": -60, \"video\": false,"
      " \"beats\": false}\n",
      "m.jsonl");
  const pipeline::RenderJob a = batch::ItemJob(m.items[0], "out");
  EXPECT_EQ(a.text, "Hi there.");
  EXPECT_EQ(a.emotion, Emotion::kJoy);
  EXPECT_TRUE(a.video);
  EXPECT_TRUE(a.beats);
  EXPECT_FALSE(a.progress);
  EXPECT_EQ(a.output_dir, "out/a");
  const pipeline::RenderJob b = batch::ItemJob(m.items[1], "out", /*verbose=*/true);
  EXPECT_EQ(b.emotion, Emotion::kAnger);
  EXPECT_EQ(b.model, "baseline");
  EXPECT_EQ(b.render.quality, render::Quality::kDraft);
  EXPECT_EQ(b.render.width, 160);
  EXPECT_EQ(b.render.height, 120);
  EXPECT_EQ(b.render.camera, "front");
  EXPECT_EQ(b.fps, 25.0);
  EXPECT_EQ(b.lead_ms, -60.0);
  EXPECT_FALSE(b.video);
  EXPECT_FALSE(b.beats);
  EXPECT_TRUE(b.progress);
  EXPECT_EQ(b.output_dir, "out/b");
}

TEST(BatchCommandTest, ThreeShardsPlusMergeGiveTheReportOfOneRun) {
  const std::string dir = testing::TempDir("batch_cli");
  const std::string manifest = dir + "/six.jsonl";
  testing::WriteBytes(manifest, SixItems());

  const ProcessResult one = Gesture({"batch", manifest, "-o", dir + "/one", "--jobs", "2"});
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_NE(one.output.find("[batch 6/6]"), std::string::npos) << one.output;
  const nlohmann::json report = ReadJson(dir + "/one/batch.json");
  ASSERT_EQ(report["items"].size(), 6u);
  EXPECT_EQ(report["shard"], (nlohmann::json{{"index", 0}, {"count", 1}}));
  const std::vector<std::string> ids = {"wave", "calm", "storm", "rain", "dark", "sun"};
  for (size_t k = 0; k < ids.size(); ++k) {
    const auto& item = report["items"][k];
    EXPECT_EQ(item["id"], ids[k]);
    EXPECT_EQ(item["index"], k);
    EXPECT_EQ(item["status"], "passed") << item.dump();
    EXPECT_GT(item["timing"]["gestures"].get<int>(), 0) << item.dump();
    EXPECT_EQ(item["timing"], ReadJson(dir + "/one/" + ids[k] + "/timing.json")["summary"]);
    EXPECT_GT(item["wall_s"].get<double>(), 0.0);
  }
  EXPECT_TRUE(fs::exists(dir + "/one/wave/video.mp4"));
  EXPECT_FALSE(fs::exists(dir + "/one/sun/video.mp4"));  // "video": false
  EXPECT_TRUE(report["totals"]["all_passed"].get<bool>());
  EXPECT_EQ(report["totals"]["passed"], 6);

  std::vector<std::string> merge = {"batch", "merge", "-o", dir + "/merged"};
  for (int s = 0; s < 3; ++s) {
    const std::string out = dir + "/shard" + std::to_string(s);
    const ProcessResult run = Gesture({"batch", manifest, "-o", out, "--shard", std::to_string(s) + "/3"});
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json part = ReadJson(out + "/batch.json");
    EXPECT_EQ(part["shard"], (nlohmann::json{{"index", s}, {"count", 3}}));
    ASSERT_EQ(part["items"].size(), 2u);  // items s and s + 3
    EXPECT_EQ(part["items"][0]["index"], s);
    EXPECT_EQ(part["items"][1]["index"], s + 3);
    EXPECT_FALSE(fs::exists(out + "/" + ids[static_cast<size_t>((s + 1) % 3)]));
    merge.push_back(out);
  }
  std::swap(merge[4], merge[6]);  // shard order on the command line does not matter
  const ProcessResult merged = Gesture(merge);
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  const nlohmann::json joined = ReadJson(dir + "/merged/batch.json");
  EXPECT_TRUE(joined["shard"].is_null());
  EXPECT_EQ(joined["merged_from"].size(), 3u);
  EXPECT_EQ(Comparable(joined), Comparable(report));
  for (const std::string& id : ids) {
    EXPECT_EQ(ReadFile(dir + "/merged/" + id + "/timing.json"), ReadFile(dir + "/one/" + id + "/timing.json")) << id;
  }
  // Merging an incomplete set of shards is an error (exit 2), not a short report.
  const ProcessResult partial = Gesture({"batch", "merge", "-o", dir + "/partial", dir + "/shard0", dir + "/shard2"});
  EXPECT_EQ(partial.exit_code, 2) << partial.output;
  EXPECT_NE(partial.output.find("missing shards: 1/3"), std::string::npos) << partial.output;
}

TEST(BatchCommandTest, ResumeSkipsCompleteItemsAndRendersTheRest) {
  const std::string dir = testing::TempDir("batch_cli");
  const std::string manifest = dir + "/two.jsonl";
  testing::WriteBytes(manifest,
                      "{\"id\": \"a\", \"text\": \"The huge wave.\", \"emotion\": \"joy\", \"model\": \"baseline\", "
                      "\"quality\": \"draft\", \"size\": \"160x120\"}\n"
                      "{\"id\": \"b\", \"text\": \"So calm.\", \"emotion\": \"sadness\", \"model\": \"baseline\", "
                      "\"video\": false}\n");
  const std::string out = dir + "/out";
  ASSERT_EQ(Gesture({"batch", manifest, "-o", out}).exit_code, 0);
  const nlohmann::json first = ReadJson(out + "/batch.json");
  const auto video_time = fs::last_write_time(out + "/a/video.mp4");

  const ProcessResult again = Gesture({"batch", manifest, "-o", out});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  nlohmann::json second = ReadJson(out + "/batch.json");
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(second["items"][k]["status"], "skipped_complete");
    EXPECT_TRUE(second["items"][k]["pass"].get<bool>());
    EXPECT_EQ(second["items"][k]["timing"], first["items"][k]["timing"]);
  }
  EXPECT_EQ(second["totals"]["skipped_complete"], 2);
  EXPECT_EQ(fs::last_write_time(out + "/a/video.mp4"), video_time);

  // An item whose outputs are incomplete is rendered again; the other stays skipped.
  fs::remove(out + "/b/trajectory.csv");
  ASSERT_EQ(Gesture({"batch", manifest, "-o", out}).exit_code, 0);
  second = ReadJson(out + "/batch.json");
  EXPECT_EQ(second["items"][0]["status"], "skipped_complete");
  EXPECT_EQ(second["items"][1]["status"], "passed");
  EXPECT_EQ(second["items"][1]["timing"], first["items"][1]["timing"]);
  EXPECT_TRUE(fs::exists(out + "/b/trajectory.csv"));

  // --no-resume renders everything.
  ASSERT_EQ(Gesture({"batch", manifest, "-o", out, "--no-resume"}).exit_code, 0);
  EXPECT_EQ(ReadJson(out + "/batch.json")["totals"]["passed"], 2);
}

TEST(BatchCommandTest, AFailingItemIsRecordedAndTheOthersGoOn) {
  const std::string dir = testing::TempDir("batch_cli");
  testing::WriteBytes(dir + "/broken.TextGrid", "this is not a TextGrid\n");
  const std::string manifest = dir + "/mixed.jsonl";
  const std::string common = "\"model\": \"baseline\", \"quality\": \"draft\", \"size\": \"160x120\"";
  testing::WriteBytes(
      manifest, "{\"id\": \"good1\", \"text\": \"The huge wave.\", \"emotion\": \"joy\", " + common + "}\n" +
                    "{\"id\": \"nocam\", \"text\": \"The huge wave.\", \"emotion\": \"joy\", \"camera\": "
                    "\"no_such_camera\", " +
                    common + "}\n" +
                    "{\"id\": \"badtimings\", \"timings\": \"broken.TextGrid\", \"emotion\": \"joy\", " + common +
                    "}\n" + "{\"id\": \"good2\", \"text\": \"So calm.\", \"emotion\": \"sadness\", " + common + "}\n");
  const ProcessResult run = Gesture({"batch", manifest, "-o", dir + "/out", "--jobs", "2"});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  const nlohmann::json report = ReadJson(dir + "/out/batch.json");
  ASSERT_EQ(report["items"].size(), 4u);
  EXPECT_EQ(report["items"][0]["status"], "passed");
  EXPECT_EQ(report["items"][1]["status"], "error");
  EXPECT_NE(report["items"][1]["error"].get<std::string>().find("render: [gesture.render.camera]"), std::string::npos)
      << report["items"][1].dump();
  EXPECT_EQ(report["items"][2]["status"], "error");
  EXPECT_NE(report["items"][2]["error"].get<std::string>().find("prepare: "), std::string::npos);
  EXPECT_NE(report["items"][2]["error"].get<std::string>().find("broken.TextGrid"), std::string::npos)
      << report["items"][2].dump();
  EXPECT_EQ(report["items"][3]["status"], "passed");
  EXPECT_EQ(report["totals"]["error"], 2);
  EXPECT_FALSE(report["totals"]["all_passed"].get<bool>());
  EXPECT_TRUE(fs::exists(dir + "/out/good2/timing.json"));
  EXPECT_FALSE(fs::exists(dir + "/out/nocam/timing.json"));
}

TEST(BatchCommandTest, ManifestAndShardErrorsExitTwoNamingWhere) {
  const std::string dir = testing::TempDir("batch_cli");
  const std::string manifest = dir + "/bad.jsonl";
  testing::WriteBytes(manifest,
                      "{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\"}\n\n"
                      "{\"id\": \"b\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"speed\": 2}\n");
  ProcessResult run = Gesture({"batch", manifest, "-o", dir + "/out"});
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find(manifest + ":3: speed: unknown field"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(dir + "/out/a"));

  testing::WriteBytes(manifest, "{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\"}\n");
  run = Gesture({"batch", manifest, "-o", dir + "/out", "--shard", "3/3"});
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("--shard"), std::string::npos) << run.output;
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  ::unsetenv("JOB_COMPLETION_INDEX");
  run = Gesture({"batch", manifest, "-o", dir + "/out", "--shard", "auto"});
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("JOB_COMPLETION_INDEX"), std::string::npos) << run.output;
}

// --shard auto inside a (simulated) Slurm array task: task 7 of --array=5-7 is shard 2/3, which owns no item of
// a one-item manifest, so it writes an empty report and exits 0.
TEST(BatchCommandTest, ShardAutoReadsTheSlurmArrayVariables) {
  const std::string dir = testing::TempDir("batch_cli");
  const std::string manifest = dir + "/one.jsonl";
  testing::WriteBytes(manifest, "{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\"}\n");
  ::setenv("SLURM_ARRAY_TASK_ID", "7", 1);
  ::setenv("SLURM_ARRAY_TASK_MIN", "5", 1);
  ::setenv("SLURM_ARRAY_TASK_COUNT", "3", 1);
  const ProcessResult run = Gesture({"batch", manifest, "-o", dir + "/out", "--shard", "auto"});
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  ::unsetenv("SLURM_ARRAY_TASK_MIN");
  ::unsetenv("SLURM_ARRAY_TASK_COUNT");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json report = ReadJson(dir + "/out/batch.json");
  EXPECT_EQ(report["shard"], (nlohmann::json{{"index", 2}, {"count", 3}}));
  EXPECT_TRUE(report["items"].empty());
}

}  // namespace
}  // namespace gesture
