// gesture render, end to end: every output file, the video's streams, and the timing of every stroke.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "core/file_util.h"
#include "core/subprocess.h"
#include "render/video_writer.h"
#include "support/gesture_cli.h"

namespace gesture {
namespace {

namespace fs = std::filesystem;

const std::string kText =
    "I remember the huge waves crashing on the rocks, and the tiny boat spinning round and round while we held "
    "on tight. Then the storm broke, the sky opened up, and everything was suddenly calm and bright.";

fs::path OutDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gesture_cli_render_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

// The shipped baseline predictor, so the test does not depend on which trained model is installed.
ProcessResult Gesture(std::vector<std::string> args) {
  args.insert(args.end(), {"--model", "baseline"});
  return testing::Gesture(std::move(args));
}

nlohmann::json ReadJson(const fs::path& path) { return nlohmann::json::parse(ReadFile(path.string())); }

// Every emotion's clips, played in the simulation: every measured stroke is within the lenient band and most
// within the tight band. The counts are printed so regressions in animation timing are visible in the log.
TEST(RenderCommandTest, EveryEmotionsStrokesLandOnTheirWords) {
  int total = 0, tight = 0;
  for (const std::string emotion : {"neutral", "joy", "sadness", "anger", "fear", "surprise", "disgust", "contempt"}) {
    const fs::path dir = OutDir("sim_" + emotion);
    const ProcessResult run =
        Gesture({"render", "--text", kText, "--emotion", emotion, "-o", dir.string(), "--no-video"});
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json timing = ReadJson(dir / "timing.json");
    const auto& summary = timing["summary"];
    EXPECT_GT(summary["gestures"].get<int>(), 0) << emotion;
    EXPECT_EQ(summary["miss"].get<int>(), 0) << emotion;
    EXPECT_TRUE(summary["pass"].get<bool>()) << emotion;
    for (const auto& g : timing["gestures"]) EXPECT_NE(g["band"], "miss") << emotion << " " << g.dump();
    total += summary["gestures"].get<int>();
    tight += summary["tight"].get<int>();
    std::printf("%-9s %2d gestures, %2d tight, %2d lenient\n", emotion.c_str(), summary["gestures"].get<int>(),
                summary["tight"].get<int>(), summary["lenient"].get<int>());
  }
  std::printf("all       %2d gestures, %2d tight\n", total, tight);
  EXPECT_GE(tight, total * 8 / 10) << "most strokes must be in the tight band";
}

// The strokes are measured, not copied from the plan: without lag compensation the robot's strokes land later
// than planned by its actuators' tracking lag.
TEST(RenderCommandTest, WithoutLagCompensationStrokesLandLate) {
  const fs::path dir = OutDir("no_lag");
  // Co-articulation plans its blends on the calibrated lag, so it is off here too: this measures the lag alone.
  const ProcessResult run = Gesture({"render", "--text", kText, "--emotion", "anger", "-o", dir.string(), "--no-video",
                                     "--no-lag-compensation", "--no-coarticulation"});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json timing = ReadJson(dir / "timing.json");
  EXPECT_GT(timing["summary"]["mean_sim_lag_ms"].get<double>(), 20.0);
  for (const auto& g : timing["gestures"]) {
    EXPECT_GT(g["sim_stroke_ms"].get<double>(), g["planned_stroke_ms"].get<double>()) << g.dump();
  }
}

TEST(RenderCommandTest, CoarticulationPlaysMoreGesturesAndKeepsTheBands) {
  for (const char* emotion : {"joy", "surprise"}) {
    const fs::path with = OutDir(std::string("coart_") + emotion);
    const fs::path without = OutDir(std::string("nocoart_") + emotion);
    ProcessResult run = Gesture({"render", "--text", kText, "--emotion", emotion, "-o", with.string(), "--no-video"});
    ASSERT_EQ(run.exit_code, 0) << run.output;
    run = Gesture(
        {"render", "--text", kText, "--emotion", emotion, "-o", without.string(), "--no-video", "--no-coarticulation"});
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json a = ReadJson(with / "timing.json"), b = ReadJson(without / "timing.json");
    const nlohmann::json tl = ReadJson(with / "timeline.json");
    EXPECT_GT(a["gestures"].size(), b["gestures"].size()) << emotion;
    EXPECT_EQ(a["summary"]["miss"].get<int>(), 0) << emotion;
    EXPECT_TRUE(a["summary"]["pass"].get<bool>()) << emotion;
    int blended = 0;
    for (const auto& g : tl["gestures"]) blended += g["adjustment"] == "coarticulated";
    EXPECT_GT(blended, 0) << emotion;
    for (const auto& d : tl["dropped"]) EXPECT_NE(d["reason_id"], "overlap_weaker") << d.dump();
  }
}

TEST(RenderCommandTest, WritesEveryFileAndAVideoWithTheSpeech) {
  const fs::path dir = OutDir("video");
  const ProcessResult run = Gesture({"render", "--text", "The huge wave crashed on the tiny boat.", "--emotion",
                                     "surprise", "-o", dir.string(), "--quality", "draft", "--size", "320x240"});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* name : {"speech.wav", "words.json", "prediction.json", "timeline.json", "timeline.bml",
                           "captions.vtt", "video.mp4", "contact_sheet.png", "timing.json", "trajectory.csv"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
  const nlohmann::json words = ReadJson(dir / "words.json");
  ASSERT_EQ(words["words"].size(), 8u);
  const double duration_s = words["duration_ms"].get<double>() / 1000.0;
  const render::VideoInfo video = render::ProbeVideo((dir / "video.mp4").string());
  EXPECT_EQ(video.width, 320);
  EXPECT_EQ(video.height, 240);
  EXPECT_EQ(video.video_codec, "h264");
  EXPECT_TRUE(video.has_audio);
  EXPECT_NEAR(video.frames, static_cast<int>(duration_s * 30), 1);
  EXPECT_NEAR(video.duration_s, duration_s, 0.1);

  const nlohmann::json timing = ReadJson(dir / "timing.json");
  const nlohmann::json timeline = ReadJson(dir / "timeline.json");
  ASSERT_FALSE(timing["gestures"].empty());
  int compared = 0;
  for (const auto& g : timing["gestures"]) {
    ASSERT_FALSE(g["frame_stroke_ms"].is_null());
    // The frame measurement sees the same stroke as the simulation, within one frame, for a gesture played on its
    // own. (A blended one shares the picture with its neighbour's fade: docs/timing-checks.md.)
    bool blended = false;
    for (const auto& t : timeline["gestures"])
      if (t["word_index"] == g["word_index"])
        blended = t["coarticulated_from"].get<int>() >= 0 || t["adjustment"] == "blended_into_next";
    if (blended) continue;
    ++compared;
    EXPECT_LE(std::abs(g["frame_stroke_ms"].get<double>() - g["sim_stroke_ms"].get<double>()), 1000.0 / 30 + 1)
        << g.dump();
  }
  fs::remove_all(dir.parent_path());
}

TEST(RenderCommandTest, ImportedTimingsWithoutAudioGetASilentTrack) {
  const fs::path dir = OutDir("imported");
  fs::create_directories(dir);
  const std::string timings = (dir / "take.json").string();
  WriteFileAtomic(timings, R"({"words": [{"word": "a", "start_ms": 100, "end_ms": 300},
                                          {"word": "huge", "start_ms": 900, "end_ms": 1400},
                                          {"word": "mountain", "start_ms": 1400, "end_ms": 2100}]})");
  const ProcessResult run = Gesture({"render", "--timings", timings, "--text", "A huge mountain!", "--emotion", "joy",
                                     "-o", (dir / "out").string(), "--no-video"});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json words = ReadJson(dir / "out" / "words.json");
  EXPECT_EQ(words["words"][1]["start_ms"], 900.0);
  EXPECT_TRUE(fs::exists(dir / "out" / "speech.wav"));
  fs::remove_all(dir.parent_path());
}

// The shipped mapping with joy's mid bin playing the joy_high clip, written into `dir` with the shipped clips'
// paths (a designer's first prototype: a remap).
std::string JoyMidPlaysJoyHigh(const fs::path& dir) {
  const std::string clips = std::string(GESTURE_SOURCE_ROOT) + "/animations/";
  nlohmann::json index = ReadJson(clips + "library.json");
  index["name"] = "joy-mid-high";
  index["idle"] = clips + index["idle"].get<std::string>();
  for (auto& [emotion, bins] : index["clips"].items())
    for (auto& [bin, files] : bins.items())
      for (auto& file : files) file = clips + file.get<std::string>();
  index["clips"]["joy"]["mid"] = {clips + "joy_high.json"};
  fs::create_directories(dir);
  WriteFileAtomic((dir / "library.json").string(), index.dump(2));
  return (dir / "library.json").string();
}

// A remap is a mapping like any other: lint warns and passes, and render --compare plays it and says where: in
// changes.md / changes.json, in B's timeline.json (only on the remapped gestures) and B's review page.
TEST(RenderCommandTest, CompareWithARemappedClipSaysWhereItPlayed) {
  const fs::path dir = OutDir("remap");
  const std::string mapping = JoyMidPlaysJoyHigh(dir / "mapping");
  const ProcessResult lint = testing::Gesture({"lint", "--mapping", mapping});
  ASSERT_EQ(lint.exit_code, 0) << lint.output;
  EXPECT_NE(lint.output.find("  warning: [gesture.library.remapped] " + mapping +
                             ": clips.joy.mid[0]: clip 'joy_high' (authored for joy/high) is listed under joy/mid\n"),
            std::string::npos)
      << lint.output;
  EXPECT_NE(lint.output.find("lint: no issues, 1 warning(s) above"), std::string::npos) << lint.output;

  // "crashed" and "boat" are mid-intensity words for the baseline under joy.
  const ProcessResult run =
      Gesture({"render", "--text", "The huge wave crashed on the tiny boat.", "--emotion", "joy", "--compare", mapping,
               "-o", (dir / "ab").string(), "--quality", "draft", "--size", "160x120", "--no-video"});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string md = ReadFile((dir / "ab" / "changes.md").string());
  EXPECT_NE(md.find("\nRemapped clips (listed under another emotion or bin than their metadata names):\n\n- B: "
                    "joy_high (authored for joy/high) as joy/mid (clips.joy.mid[0]): played on \""),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("- A: "), std::string::npos) << "the shipped mapping remaps nothing\n" << md;
  const nlohmann::json changes = ReadJson(dir / "ab" / "changes.json");
  ASSERT_EQ(changes["remaps"]["b"].size(), 1u) << changes.dump(2);
  EXPECT_EQ(changes["remaps"]["b"][0]["field"], "clips.joy.mid[0]");
  EXPECT_TRUE(changes["remaps"]["a"].empty());

  const nlohmann::json a = ReadJson(dir / "ab" / "A" / "timeline.json");
  for (const auto& g : a["gestures"]) EXPECT_FALSE(g.contains("authored_for")) << g.dump();
  const nlohmann::json b = ReadJson(dir / "ab" / "B" / "timeline.json");
  std::vector<int> remapped;
  for (const auto& g : b["gestures"]) {
    const bool mid = g["bin"] == "mid";
    EXPECT_EQ(g.contains("authored_for"), mid) << g.dump();
    if (!mid) continue;
    EXPECT_EQ(g["clip"], "joy_high");
    EXPECT_EQ(g["authored_for"], (nlohmann::json{{"emotion", "joy"}, {"bin", "high"}}));
    remapped.push_back(g["word_index"].get<int>());
  }
  ASSERT_FALSE(remapped.empty()) << "no mid-intensity gesture was kept: " << b.dump(2);
  EXPECT_EQ(changes["remaps"]["b"][0]["word_indices"].get<std::vector<int>>(), remapped);

  const std::string page = ReadFile((dir / "ab" / "B" / "review.html").string());
  size_t notes = 0;
  for (size_t at = page.find("remapped: (authored for joy/high)"); at != std::string::npos;
       at = page.find("remapped: (authored for joy/high)", at + 1))
    ++notes;
  EXPECT_EQ(notes, remapped.size()) << "one note in the offsets table per remapped gesture";
  EXPECT_EQ(ReadFile((dir / "ab" / "A" / "review.html").string()).find("authored for"), std::string::npos);
  fs::remove_all(dir.parent_path());
}

TEST(RenderCommandTest, BadInputGetsAClearErrorAndNoOutput) {
  const fs::path dir = OutDir("bad");
  ProcessResult run = Gesture({"render", "--text", "hello", "--emotion", "love", "-o", dir.string()});
  EXPECT_EQ(run.exit_code, 2);  // a usage error, found before anything is made
  EXPECT_NE(run.output.find("[gesture.cli.bad_value] --emotion: unknown emotion 'love'"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("contempt"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(dir));
  run = Gesture({"render", "--text", "hello", "--emotion", "joy", "-o", dir.string(), "--size", "641x480"});
  EXPECT_EQ(run.exit_code, 2);  // a usage error (docs/errors.md, "Usage errors and exit codes")
  EXPECT_NE(run.output.find("[gesture.cli.size]"), std::string::npos) << run.output;
  run = Gesture({"render", "--text", "hello", "--emotion", "joy", "-o", dir.string(), "--lead-ms", "-300"});
  EXPECT_EQ(run.exit_code, 2);
  // checked where the flag is parsed (src/cli/number_option.h), before any speech is made
  EXPECT_EQ(run.output, "error: [gesture.cli.number] --lead-ms: expected a number in [-160, 0], got '-300'\n");
  EXPECT_FALSE(fs::exists(dir));
}

// --stats-json to a device that takes no bytes (a full disk): the render fails naming the file and why, instead of
// exiting 0 with the figures lost, and the device stays a device (no temporary renamed over it).
TEST(RenderCommandTest, StatsThatCannotBeWrittenFailTheRender) {
  const fs::path dir = OutDir("stats_full");
  const ProcessResult run = Gesture({"render", "--text", "Hello there.", "--emotion", "joy", "-o", dir.string(),
                                     "--no-video", "--stats-json", "/dev/full"});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("error: [gesture.io.write] /dev/full: "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("No space left on device"), std::string::npos) << run.output;
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  // a render's standard output to a full disk fails too
  const ProcessResult to_full =
      RunProcess({"/bin/sh", "-c", "exec \"$0\" \"$@\" > /dev/full", GESTURE_BINARY, "render", "--text", "Hello there.",
                  "--emotion", "joy", "-o", dir.string(), "--no-video", "--model", "baseline"},
                 /*merge_stderr=*/true);
  EXPECT_EQ(to_full.exit_code, 1) << to_full.output;
  EXPECT_NE(to_full.output.find("[gesture.io.write] standard output: "), std::string::npos) << to_full.output;
}

}  // namespace
}  // namespace gesture
