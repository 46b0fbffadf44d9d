// Usage errors through the real gesture executable (src/cli/usage_error.cc): every class of CLI11 parse error, on
// several subcommands, comes out as `error: [gesture.cli.<id>] <flag>: <message>` with exit status 2, never in
// CLI11's words; --help still exits 0. Also: standard output that cannot be written fails the command.
#include "cli/usage_error.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/subprocess.h"
#include "support/gesture_cli.h"
#include "support/temp_dir.h"

namespace gesture::cli {
namespace {

using gesture::testing::Gesture;

// Phrases of CLI11's own messages; none may reach the user.
const std::vector<std::string> kCli11Phrases = {"Run with --help",
                                                "The following argument",
                                                "is required",
                                                "not in {",
                                                "At Most",
                                                "required but received",
                                                "Could not convert",
                                                "File does not exist",
                                                "Directory does not exist",
                                                "excludes",
                                                "Expected exactly",
                                                "required TEXT missing",
                                                "A subcommand"};

struct UsageCase {
  std::vector<std::string> args;
  std::string line;  // the whole output: "error: [gesture.cli.<id>] ..." (a prefix when `prefix_only`)
  bool prefix_only = false;
};

void ExpectUsageError(const UsageCase& c) {
  const ProcessResult run = Gesture(c.args);
  std::string shown;
  for (const std::string& arg : c.args) shown += arg + " ";
  EXPECT_EQ(run.exit_code, kUsageExitCode) << shown << "\n" << run.output;
  if (c.prefix_only) {
    EXPECT_EQ(run.output.rfind(c.line, 0), 0u) << shown << "\n" << run.output;
  } else {
    EXPECT_EQ(run.output, c.line + "\n") << shown;
  }
  EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << shown << "\n" << run.output;
  for (const std::string& phrase : kCli11Phrases) {
    EXPECT_EQ(run.output.find(phrase), std::string::npos) << shown << ": CLI11's '" << phrase << "' in\n" << run.output;
  }
}

TEST(UsageErrorTest, UnknownFlagsNameTheFlagAndListTheCommandsFlags) {
  ExpectUsageError({{"check", "out", "--colour", "red"},
                    "error: [gesture.cli.unknown_flag] --colour: gesture check has no such flag; its flags: --help, "
                    "--band, --golden, --tolerance-ms, --max-disagreement-ms (see gesture check --help)"});
  ExpectUsageError({{"predict", "--text", "hi", "--bogus=1"},
                    "error: [gesture.cli.unknown_flag] --bogus: gesture predict has no such flag; its flags: --help, "
                    "--text, --mapping, --emotion, --model, --baseline, --json, --threads, --init-untrained, "
                    "--preset, --seed (see gesture predict --help)"});
  ExpectUsageError({{"batch", "merge", "-o", "m", "a", "-x"},
                    "error: [gesture.cli.unknown_flag] -x: gesture batch merge has no such flag; its flags: --help, "
                    "--output, --no-link (see gesture batch merge --help)"});
  ExpectUsageError(
      {{"--frobnicate"}, "error: [gesture.cli.unknown_flag] --frobnicate: gesture has no such flag", true});
}

TEST(UsageErrorTest, UnknownSubcommandsListTheKnownOnes) {
  ExpectUsageError({{"rendr", "--text", "hi"},
                    "error: [gesture.cli.unknown_command] unknown subcommand 'rendr' of gesture; "
                    "expected one of ",
                    true});
  ExpectUsageError({{"embeddings", "nope"},
                    "error: [gesture.cli.unknown_command] unknown subcommand 'nope' of gesture embeddings; expected "
                    "one of encode, convert, lookup"});
}

TEST(UsageErrorTest, ExtraArgumentsSayWhatTheCommandTakes) {
  ExpectUsageError({{"check", "a", "b"},
                    "error: [gesture.cli.extra_argument] unexpected argument 'b'; gesture check takes the arguments "
                    "DIR besides its flags (see gesture check --help)"});
  ExpectUsageError({{"predict", "--text", "hi", "there"},
                    "error: [gesture.cli.extra_argument] unexpected argument 'there'; gesture predict takes no "
                    "arguments besides its flags (see gesture predict --help)"});
}

TEST(UsageErrorTest, MissingRequiredFlagsArgumentsAndSubcommands) {
  ExpectUsageError({{"check"},
                    "error: [gesture.cli.required] DIR: not given; gesture check needs this argument (Render folder "
                    "(its timing.json) or a timing.json file)"});
  ExpectUsageError({{"snapshot"},
                    "error: [gesture.cli.required] --output: not given; gesture snapshot needs this "
                    "flag (Output PNG)"});
  ExpectUsageError({{"batch", "merge", "shard0"},
                    "error: [gesture.cli.required] --output: not given; gesture batch merge needs this flag (Merged "
                    "folder)"});
  ExpectUsageError({{"embeddings"},
                    "error: [gesture.cli.required] gesture embeddings needs a subcommand: encode, convert, lookup "
                    "(see gesture embeddings --help)"});
  // batch checks its own (merge has an -o of its own): it used to print a bare usage line
  ExpectUsageError({{"batch", "renders.jsonl"},
                    "error: [gesture.cli.required] --output: not given; gesture batch needs a manifest and an output "
                    "folder: gesture batch MANIFEST.jsonl -o OUT (or gesture batch merge -o MERGED OUT...; see "
                    "gesture batch --help)"});
  ExpectUsageError({{"predict"},
                    "error: [gesture.cli.required] --text: not given; gesture predict needs a text (or "
                    "--init-untrained DIR)"});
}

TEST(UsageErrorTest, AFlagWithoutItsValue) {
  ExpectUsageError({{"check", "out", "--band"},
                    "error: [gesture.cli.missing_value] --band: expected one of tight, lenient after --band"});
  ExpectUsageError(
      {{"predict", "--text"}, "error: [gesture.cli.missing_value] --text: expected a value (TEXT) after --text"});
  ExpectUsageError(
      {{"snapshot", "-o"}, "error: [gesture.cli.missing_value] --output: expected a value (TEXT) after --output"});
}

TEST(UsageErrorTest, AFlagGivenTwiceIsRefused) {
  ExpectUsageError({{"check", "out", "--band", "tight", "--band", "lenient"},
                    "error: [gesture.cli.repeated_flag] --band: given 2 times ('tight', 'lenient'); it takes one "
                    "value, give it once"});
  ExpectUsageError({{"predict", "--text", "a", "--text", "b", "--text", "c"},
                    "error: [gesture.cli.repeated_flag] --text: given 3 times ('a', 'b', 'c'); it takes one value, "
                    "give it once"});
  ExpectUsageError({{"predict", "--text", "hi", "--threads", "1", "--threads=2"},
                    "error: [gesture.cli.repeated_flag] --threads: given 2 times ('1', '2'); it takes one value, "
                    "give it once"});
}

TEST(UsageErrorTest, EnumeratedValuesListTheAllowedOnes) {
  ExpectUsageError({{"check", "out", "--band", "strict"},
                    "error: [gesture.cli.bad_value] --band: expected one of tight, lenient, got 'strict'"});
  ExpectUsageError({{"snapshot", "-o", "x.png", "--quality", "ultra"},
                    "error: [gesture.cli.bad_value] --quality: expected one of draft, review, final, got 'ultra'"});
  ExpectUsageError({{"predict", "--text", "hi", "--json=maybe"},
                    "error: [gesture.cli.bad_value] --json: is a switch: give it alone (or =true, =false), got "
                    "'maybe'"});
}

// An unknown emotion is a bad flag value like any other: exit 2, before the command loads anything.
TEST(UsageErrorTest, AnUnknownEmotionIsABadValue) {
  const std::string expected =
      "unknown emotion 'love'; expected one of neutral, joy, sadness, anger, fear, surprise, "
      "disgust, contempt (happiness = joy)";
  ExpectUsageError(
      {{"predict", "--text", "hi", "--emotion", "love"}, "error: [gesture.cli.bad_value] --emotion: " + expected});
  ExpectUsageError({{"render", "--text", "hi", "--emotion", "love", "-o", testing::TempDir("cli_emotion") + "/out"},
                    "error: [gesture.cli.bad_value] --emotion: " + expected});
  ExpectUsageError(
      {{"grid", "--text", "hi", "--emotions", "joy,,love", "-o", testing::TempDir("cli_emotion") + "/grid"},
       "error: [gesture.cli.bad_value] --emotions: " + expected});
  ExpectUsageError({{"bench", "--emotion", "love"}, "error: [gesture.cli.bad_value] --emotion: " + expected});
}

TEST(UsageErrorTest, MissingFilesAndFolders) {
  const std::string dir = testing::TempDir("cli_usage");
  ExpectUsageError({{"speak", "--timings", dir + "/none.TextGrid", "-o", dir + "/out"},
                    "error: [gesture.cli.missing_file] --timings: no such file: '" + dir +
                        "/none.TextGrid' (expected an existing file)"});
  ExpectUsageError({{"render", "--text", "hi", "--emotion", "joy", "-o", dir + "/out", "--timings", dir},
                    "error: [gesture.cli.missing_file] --timings: '" + dir +
                        "' is a folder; expected an existing "
                        "file"});
  ExpectUsageError(
      {{"review", dir + "/none"},
       "error: [gesture.cli.missing_file] DIR: no such folder: '" + dir + "/none' (expected an existing folder)"});
}

TEST(UsageErrorTest, FlagsThatExcludeEachOther) {
  ExpectUsageError({{"lint", "--animations", "animations", "--mapping", GESTURE_SOURCE_ROOT "/animations/library.json"},
                    "error: [gesture.cli.conflict] --animations: cannot be combined with --mapping; give one of them"});
}

TEST(UsageErrorTest, NumbersOutOfRangeExitAsUsageErrors) {
  ExpectUsageError({{"predict", "--text", "hi", "--threads", "0"},
                    "error: [gesture.cli.number] --threads: expected an integer in [1, 256], got '0'"});
}

TEST(UsageErrorTest, HelpStillWorks) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"check", "--help"}, {"render", "--help"}, {"batch", "merge", "--help"}, {"--help"}, {"check", "-h"}}) {
    const ProcessResult run = Gesture(args);
    EXPECT_EQ(run.exit_code, 0) << args[0] << "\n" << run.output;
    EXPECT_NE(run.output.find("Usage:"), std::string::npos) << run.output;
    EXPECT_EQ(run.output.find("error:"), std::string::npos) << run.output;
  }
  // the allowed values still show as CLI::IsMember showed them
  EXPECT_NE(Gesture({"check", "--help"}).output.find("TEXT:{tight,lenient}"), std::string::npos);
  EXPECT_EQ(Gesture({"--version"}).exit_code, 0);
}

// Standard output that cannot take the data (a full disk): the command fails with io.write instead of exit 0.
ProcessResult GestureToDevFull(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"/bin/sh", "-c", "exec \"$0\" \"$@\" > /dev/full", GESTURE_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  return RunProcess(argv, /*merge_stderr=*/true);
}

TEST(UsageErrorTest, AnOutputThatCannotBeWrittenFailsTheCommand) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"predict", "--text", "hello there", "--json"}, {"predict", "--text", "hello there", "--baseline"}}) {
    const ProcessResult run = GestureToDevFull(args);
    EXPECT_EQ(run.exit_code, 1) << run.output;
    EXPECT_EQ(run.output,
              "error: [gesture.io.write] standard output: cannot write the command's output: No space left on "
              "device\n");
  }
  // to a working output, the same command exits 0
  EXPECT_EQ(Gesture({"predict", "--text", "hello there", "--json"}).exit_code, 0);
}

}  // namespace
}  // namespace gesture::cli
