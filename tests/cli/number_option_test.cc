// The one checked parser of numeric flags (src/cli/number_option.h): unit cases, then the issue's cases through
// the real gesture executable.
#include "cli/number_option.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/file_util.h"
#include "support/error_id.h"
#include "support/gesture_cli.h"

namespace gesture::cli {
namespace {

using gesture::testing::ErrorWhat;
using gesture::testing::Gesture;

TEST(NumberOptionTest, AcceptsWholeFiniteNumbersInRange) {
  EXPECT_EQ(ParseNumberArgument("0.25", "--pause", {0, 10}), 0.25);
  EXPECT_EQ(ParseNumberArgument("+1e1", "--pause", {0, 10}), 10.0);
  EXPECT_EQ(ParseIntegerArgument("80", "--train-percent", {1, 99}), 80);
  EXPECT_EQ(ParseIntegerList("1,2,4", "--depths", {1, 1024}), (std::vector<int>{1, 2, 4}));
}

TEST(NumberOptionTest, RefusesNonFiniteOutOfRangeAndTrailingText) {
  for (const char* text : {"nan", "inf", "-inf", "1e999", "-1", "10.5", "1x", "", " 1", "0x10"}) {
    EXPECT_EQ(ErrorWhat([&] {
                ParseNumberArgument(text, "--pause", {0, 10});
              }),
              std::string("[gesture.cli.number] --pause: expected a number in [0, 10], got '") + text + "'");
  }
  for (const char* text : {"0", "-5", "100", "2.5", "1e3", "99999999999999999999", "nan"}) {
    EXPECT_EQ(ErrorWhat([&] {
                ParseIntegerArgument(text, "--train-percent", {1, 99});
              }),
              std::string("[gesture.cli.number] --train-percent: expected an integer in [1, 99], got '") + text + "'");
  }
  EXPECT_EQ(ErrorWhat([] {
              ParseIntegerList("1,,2", "--depths", {1, 1024});
            }),
            "[gesture.cli.number] --depths: expected an integer in [1, 1024], got ''");
}

TEST(NumberOptionTest, AddNumberChecksEveryValueOfEveryKind) {
  CLI::App app;
  double pause = 0.2;
  int jobs = 1;
  std::vector<double> snapshots;
  std::optional<double> tolerance;
  AddNumber(app, "--pause", pause, "pause", {0, 10});
  AddNumber(app, "-j,--jobs", jobs, "jobs", {1, 256});
  AddNumber(app, "--snapshot", snapshots, "snapshot", {0, 600});
  AddNumber(app, "--tolerance-ms", tolerance, "tolerance", {0, 10000});
  app.parse("--pause 2 -j 3 --snapshot 0 --snapshot 1.5 --tolerance-ms 2", false);
  EXPECT_EQ(pause, 2.0);
  EXPECT_EQ(jobs, 3);
  EXPECT_EQ(snapshots, (std::vector<double>{0, 1.5}));
  EXPECT_EQ(tolerance, 2.0);
  CLI::App again;
  AddNumber(again, "-j,--jobs", jobs, "jobs", {1, 256});
  EXPECT_EQ(ErrorWhat([&] { again.parse("-j 0", false); }),
            "[gesture.cli.number] --jobs: expected an integer in [1, 256], got '0'");
}

// Out-of-range and non-finite numbers, as a user types them, refused by each command with the flag's range.
TEST(NumberOptionTest, CommandsRefuseTheIssuesNumbers) {
  const std::string data = std::string(GESTURE_TEST_DATA) + "/beat2";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"eval", "--data", data, "--pause", "nan"},
       "[gesture.cli.number] --pause: expected a number in [0, 10], got 'nan'"},
      {{"eval", "--data", data, "--pause", "-1"},
       "[gesture.cli.number] --pause: expected a number in [0, 10], got '-1'"},
      {{"eval", "--data", data, "--train-percent", "-5"},
       "[gesture.cli.number] --train-percent: expected an integer in [1, 99], got '-5'"},
      {{"eval", "--data", data, "--max-sentences", "0"},
       "[gesture.cli.number] --max-sentences: expected an integer in [1, 10000000], got '0'"},
      {{"predict", "--text", "hi", "--threads", "0"},
       "[gesture.cli.number] --threads: expected an integer in [1, 256], got '0'"},
      {{"speak", "--text", "hi", "-o", "unused", "--rate", "1e9"},
       "[gesture.cli.number] --rate: expected an integer in [80, 450], got '1e9'"},
      {{"render", "--text", "hi", "--emotion", "joy", "-o", "unused", "--fps", "nan"},
       "[gesture.cli.number] --fps: expected a number in [1, 240], got 'nan'"},
      {{"render", "--text", "hi", "--emotion", "joy", "-o", "unused", "--lead-ms", "-1e9"},
       "[gesture.cli.number] --lead-ms: expected a number in [-160, 0], got '-1e9'"},
      {{"check", "unused", "--tolerance-ms", "-1"},
       "[gesture.cli.number] --tolerance-ms: expected a number in [0, 10000], got '-1'"},
      {{"eval", "--data", data, "--positive-classes", "metaphoric"},
       "[gesture.beat2.positive_classes] --positive-classes: unknown positive classes 'metaphoric': expected "
       "iconic+metaphoric or iconic"},
  };
  for (const auto& [args, message] : cases) {
    const ProcessResult run = Gesture(args);
    // cli.* ids are usage errors (exit 2, docs/errors.md); a module's own id (beat2.*) exits 1
    const int status = message.rfind("[gesture.cli.", 0) == 0 ? 2 : 1;
    EXPECT_EQ(run.exit_code, status) << args[0] << " " << args[args.size() - 2];
    EXPECT_EQ(run.output, "error: " + message + "\n");
  }
}

TEST(NumberOptionTest, PlaySnapshotMustFallInsideTheSequence) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("gesture_number_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string poses = (dir / "poses.json").string();
  WriteFileAtomic(poses, R"({"keyframes": [{"time_s": 0}, {"time_s": 1}]})");
  ProcessResult run = Gesture({"play", "--poses", poses, "-o", (dir / "out").string(), "--snapshot", "1e9"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "error: [gesture.cli.number] --snapshot: expected a number in [0, 600], got '1e9'\n");
  run = Gesture({"play", "--poses", poses, "-o", (dir / "out").string(), "--snapshot", "5"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output,
            "error: [gesture.cli.number] --snapshot: snapshot time 5 s is past the end of the sequence (1 s)\n");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gesture::cli
