// Every subcommand answers --help, and the smaller GL subcommands work end to end.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/file_util.h"
#include "core/paths.h"
#include "core/subprocess.h"
#include "support/gesture_cli.h"

#include <nlohmann/json.hpp>

namespace gesture {
namespace {

namespace fs = std::filesystem;

using testing::Gesture;

const std::vector<std::string> kSubcommands = {"batch",  "bench",    "check", "corpus",  "embeddings", "eval",
                                               "grid",   "lint",     "play",  "predict", "regress",    "render",
                                               "review", "snapshot", "speak", "sweep",   "train"};

TEST(CommandsTest, EverySubcommandHasHelp) {
  for (const std::string& command : kSubcommands) {
    const ProcessResult run = Gesture({command, "--help"});
    EXPECT_EQ(run.exit_code, 0) << command;
    EXPECT_NE(run.output.find("Usage"), std::string::npos) << command << ": " << run.output;
  }
}

// `gesture` alone is a usage error that lists every subcommand, in order, each with its one-line summary.
TEST(CommandsTest, NoArgumentsListsTheSubcommandsAndExits2) {
  const ProcessResult run = Gesture({});
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_EQ(run.output.rfind("gesture: simulation-backed gesture playback testbed", 0), 0u) << run.output;
  EXPECT_NE(run.output.find("Usage: gesture <subcommand> [options]"), std::string::npos) << run.output;
  size_t previous = run.output.find("Subcommands:\n");
  ASSERT_NE(previous, std::string::npos) << run.output;
  for (const std::string& command : kSubcommands) {
    const size_t at = run.output.find("\n  " + command + " ", previous);
    ASSERT_NE(at, std::string::npos) << command << ": " << run.output;
    const size_t end = run.output.find('\n', at + 1);
    const std::string line = run.output.substr(at + 1, end - at - 1);
    EXPECT_GT(line.size(), 2 + command.size() + 20) << "a summary follows the name: " << line;
    if (command == "render") {
      EXPECT_NE(line.find("   the main job: "), std::string::npos) << line;
    }
    previous = at + 1;
  }
}

TEST(CommandsTest, VersionIsTheProjectVersion) {
  const ProcessResult run = Gesture({"--version"});
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.output, "gesture 0.1.0\n");
}

// A module names its params field (RenderJob::text); the CLI prints the flag that sets it (src/cli/flag_wording.h).
TEST(CommandsTest, ModuleErrorsNameTheFlag) {
  const fs::path dir = fs::temp_directory_path() / ("gesture_cli_flags_" + std::to_string(::getpid()));
  const ProcessResult run = Gesture({"render", "--emotion", "joy", "-o", dir.string(), "--no-video"});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_EQ(run.output,
            "error: [gesture.render.params] --text: give a text to speak, or word timings (with an optional text to "
            "check them against)\n");
  EXPECT_FALSE(fs::exists(dir));
}

// speak's output folder is -o/--output as in every command; --out is its alias.
TEST(CommandsTest, SpeakTakesOutputAndTheOutAlias) {
  const fs::path dir = fs::temp_directory_path() / ("gesture_cli_speak_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string timings = (dir / "in.json").string();
  fs::create_directories(dir);
  WriteFileAtomic(timings, R"({"words": [{"word": "hello", "start_ms": 0, "end_ms": 400}], "duration_ms": 500})");
  for (const std::string flag : {"--output", "--out", "-o"}) {
    const fs::path out = dir / flag.substr(flag.find_first_not_of('-'));
    const ProcessResult run = Gesture({"speak", "--timings", timings, flag, out.string()});
    EXPECT_EQ(run.exit_code, 0) << flag << ": " << run.output;
    EXPECT_TRUE(fs::exists(out / "words.json")) << flag;
  }
  const ProcessResult help = Gesture({"speak", "--help"});
  EXPECT_NE(help.output.find("--out is an alias"), std::string::npos) << help.output;
  fs::remove_all(dir);
}

// The grid through the CLI: its table names every cell's clip, and the files it promises exist.
TEST(CommandsTest, GridPrintsEveryCellAndWritesItsFiles) {
  const fs::path dir = fs::temp_directory_path() / ("gesture_cli_grid_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const ProcessResult run =
      Gesture({"grid", "--text", "Yesterday the huge wave crashed on the tiny boat near the harbour.", "--emotions",
               "fear", "--model", "baseline", "--size", "160x120", "-o", dir.string()});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* clip : {"fear_low", "fear_mid", "fear_high"}) {
    EXPECT_NE(run.output.find(clip), std::string::npos) << run.output;
  }
  for (const char* name : {"contact_sheet.png", "grid.mp4", "grid.json", "cells/fear-high/timing.json"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
  // `gesture review` rebuilds a cell's page byte for byte from its JSON files.
  const fs::path cell = dir / "cells/fear-high";
  const std::string page = ReadFile((cell / "review.html").string());
  fs::remove(cell / "review.html");
  fs::remove(cell / "timeline.png");
  const ProcessResult review = Gesture({"review", cell.string(), "--mapping", "haru-basic"});
  ASSERT_EQ(review.exit_code, 0) << review.output;
  EXPECT_EQ(ReadFile((cell / "review.html").string()), page);
  EXPECT_TRUE(fs::exists(cell / "timeline.png"));
  EXPECT_NE(Gesture({"review", (dir / "missing").string()}).exit_code, 0);
  fs::remove_all(dir);
}

TEST(CommandsTest, SnapshotAndPlayWritePngAndVideo) {
  const fs::path dir = fs::temp_directory_path() / ("gesture_cli_commands_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  ProcessResult run = Gesture({"snapshot", "-o", (dir / "home.png").string(), "--size", "64x48", "--quality", "draft",
                               "--joint", "neck_pitch=0.3"});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(dir / "home.png"));

  const std::string poses = (dir / "poses.json").string();
  WriteFileAtomic(poses, R"({"keyframes": [{"time_s": 0}, {"time_s": 0.5, "targets": {"base_yaw": 0.5}}]})");
  run = Gesture({"play", "--poses", poses, "-o", (dir / "play").string(), "--size", "64x48", "--quality", "draft"});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* name : {"video.mp4", "contact_sheet.png", "trajectory.csv"}) {
    EXPECT_TRUE(fs::exists(dir / "play" / name)) << name;
  }
  WriteFileAtomic(poses, R"({"keyframes": [{"time_s": 0, "targets": {"base_yaw": 9}}]})");
  run = Gesture({"play", "--poses", poses, "-o", (dir / "bad").string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("[gesture.pose.range]"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("keyframes[0].targets.base_yaw"), std::string::npos) << run.output;
  fs::remove_all(dir);
}

// models/default.json names the default predictor (the lexical baseline, chosen on real annotation); the trained
// model the project ships (models/predictor, with the GloVe cache setup.sh makes) loads by name and gives content
// words a higher gesture probability than function words.
TEST(CommandsTest, PredictUsesTheShippedTrainedModel) {
  const ProcessResult by_default =
      Gesture({"predict", "--text", "We climbed the huge mountain.", "--emotion", "joy", "--json"});
  ASSERT_EQ(by_default.exit_code, 0) << by_default.output;
  EXPECT_EQ(nlohmann::json::parse(by_default.output)["model"], "lexical-baseline") << by_default.output;
  const ProcessResult run = Gesture({"predict", "--text", "We climbed the huge mountain.", "--emotion", "joy", "--json",
                                     "--model", gesture::DataPath("models/predictor")});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(run.output);
  EXPECT_NE(j["model"].get<std::string>().find("models/predictor"), std::string::npos) << j["model"];
  EXPECT_TRUE(j["meaningful"].get<bool>());
  ASSERT_EQ(j["words"].size(), 5u);
  const auto p = [&](int i) { return j["words"][static_cast<size_t>(i)]["placement_probability"].get<double>(); };
  EXPECT_GT(p(4), p(2)) << "mountain vs the";
  EXPECT_GT(p(1), p(2)) << "climbed vs the";
  const ProcessResult bad = Gesture({"predict", "--text", "x", "--emotion", "love"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("happiness = joy"), std::string::npos) << bad.output;
}

// models/paper-arousal (the paper's configuration trained on the planted arousal corpus, its model card) has
// learnt the word x emotion rule: an arousal-gated word is placed under anger and not under sadness, a word of
// the always-placed class under both (at the threshold its config.json stores).
TEST(CommandsTest, ShippedPaperConfigurationModelSeparatesTheEmotions) {
  const std::string model = gesture::DataPath("models/paper-arousal");
  const double threshold = nlohmann::json::parse(gesture::ReadFile(model + "/config.json"))["placement_threshold"];
  auto probabilities = [&](const std::string& emotion) {
    const ProcessResult run = Gesture(
        {"predict", "--text", "the huge mountain and a tiny circle", "--emotion", emotion, "--json", "--model", model});
    EXPECT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json prediction = nlohmann::json::parse(run.output);
    std::vector<double> p;
    for (const auto& w : prediction["words"]) p.push_back(w["placement_probability"]);
    return p;
  };
  const std::vector<double> anger = probabilities("anger"), sadness = probabilities("sadness");
  ASSERT_EQ(anger.size(), 7u);
  ASSERT_EQ(sadness.size(), 7u);
  EXPECT_GT(anger[2], threshold) << "mountain (arousal-gated), anger";
  EXPECT_LT(sadness[2], threshold) << "mountain (arousal-gated), sadness";
  EXPECT_GT(anger[1], threshold) << "huge (always placed), anger";
  EXPECT_GT(sadness[1], threshold) << "huge (always placed), sadness";
  EXPECT_LT(anger[0], threshold) << "the (filler)";
  EXPECT_LT(sadness[3], threshold) << "and (filler)";
}

TEST(CommandsTest, LintPassesOnTheShippedRobotAndLibrary) {
  const ProcessResult run = Gesture({"lint"});
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

TEST(CommandsTest, LintFindsAnMjcfThatDisagreesWithItsUrdf) {
  const fs::path dir = fs::temp_directory_path() / ("gesture_cli_lint_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "robots");
  fs::copy(fs::path(GESTURE_SOURCE_ROOT) / "robots" / "haru", dir / "robots" / "haru", fs::copy_options::recursive);
  const std::string mjcf = (dir / "robots" / "haru" / "haru.xml").string();
  std::string xml = ReadFile(mjcf);
  const std::string from = R"(axis="0 1 0" range="-0.6 0.6")";
  ASSERT_NE(xml.find(from), std::string::npos) << "fixture assumption: neck_pitch's default class";
  xml.replace(xml.find(from), from.size(), R"(axis="0 1 0" range="-0.5 0.6")");
  WriteFileAtomic(mjcf, xml);
  const ProcessResult run = Gesture({"lint", "--robots", (dir / "robots").string()});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("[gesture.lint.mjcf_range]"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("joint neck_pitch"), std::string::npos) << run.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gesture
