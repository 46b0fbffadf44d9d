#include "core/subprocess.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "support/scoped_env.h"

namespace gesture {
namespace {

TEST(SubprocessTest, CapturesStdoutAndTheExitCode) {
  const ProcessResult r = RunProcess({"sh", "-c", "printf 'one\\ntwo'; exit 3"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.output, "one\ntwo");
  EXPECT_EQ(RunProcess({"true"}).exit_code, 0);
}

// No shell between the caller and the program: an argument with spaces, quotes or $ arrives as one argument.
TEST(SubprocessTest, ArgumentsArePassedWithoutAShell) {
  const ProcessResult r = RunProcess({"printf", "[%s][%s]", "a b 'c'", "$HOME;*"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, "[a b 'c'][$HOME;*]");
}

TEST(SubprocessTest, StderrIsDroppedUnlessMerged) {
  const std::vector<std::string> argv = {"sh", "-c", "echo out; echo err >&2"};
  EXPECT_EQ(RunProcess(argv).output, "out\n");
  EXPECT_EQ(RunProcess(argv, /*merge_stderr=*/true).output, "out\nerr\n");
}

// stdin is /dev/null: a program that reads it ends at once instead of waiting on the test's terminal.
TEST(SubprocessTest, StdinIsEmpty) {
  const ProcessResult r = RunProcess({"cat"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, "");
}

// More than the pipe's buffer (64 KiB on Linux): the parent reads while the child writes, no deadlock.
TEST(SubprocessTest, LargeOutputIsReadWhole) {
  const ProcessResult r = RunProcess({"head", "-c", "300000", "/dev/zero"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, std::string(300000, '\0'));
}

TEST(SubprocessTest, FailuresToStartAndSignalsGiveMinusOne) {
  const ProcessResult missing = RunProcess({"gesture-no-such-program-7f3a"});
  EXPECT_EQ(missing.exit_code, -1);
  EXPECT_EQ(missing.output, "");
  EXPECT_EQ(RunProcess({}).exit_code, -1);
  const ProcessResult killed = RunProcess({"sh", "-c", "echo before; kill -9 $$"});
  EXPECT_EQ(killed.exit_code, -1);
  EXPECT_EQ(killed.output, "before\n");
}

TEST(StartedProcessTest, WaitsForItsInputAndCapturesBothStreams) {
  StartedProcess p({"sh", "-c", "read line; echo \"got $line\"; echo err >&2; exit 4"});
  const ProcessResult r = p.Finish("hello\n");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_EQ(r.output, "got hello\nerr\n");
  EXPECT_EQ(p.Finish("again").exit_code, -1) << "once";
}

// Input and output both larger than a pipe's buffer: Finish writes and reads as the child allows.
TEST(StartedProcessTest, LargeInputAndOutputDoNotDeadlock) {
  const std::string input(300000, 'x');
  StartedProcess p({"cat"});
  const ProcessResult r = p.Finish(input);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, input);
}

// A program that ends without reading its input: the write fails (EPIPE), the caller lives on.
TEST(StartedProcessTest, AProgramThatIgnoresItsInputIsNoProblem) {
  StartedProcess p({"sh", "-c", "echo done"});
  const ProcessResult r = p.Finish(std::string(1 << 20, 'y'));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, "done\n");
}

TEST(StartedProcessTest, AnUnfinishedProgramIsStoppedAndAMissingOneFails) {
  const auto start = std::chrono::steady_clock::now();
  { StartedProcess waiting({"sleep", "30"}); }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  StartedProcess missing({"gesture-no-such-program-7f3a"});
  EXPECT_EQ(missing.Finish("x").exit_code, -1);
  EXPECT_EQ(StartedProcess({}).Finish().exit_code, -1);
}

TEST(SubprocessTest, ProgramExistsSearchesPath) {
  EXPECT_TRUE(ProgramExists("sh"));
  EXPECT_FALSE(ProgramExists("gesture-no-such-program-7f3a"));
  const testing::ScopedEnv path("PATH");
  setenv("PATH", "/nonexistent-dir::/bin", 1);  // missing and empty entries are skipped
  EXPECT_TRUE(ProgramExists("sh"));
  setenv("PATH", "/nonexistent-dir", 1);
  EXPECT_FALSE(ProgramExists("sh"));
  unsetenv("PATH");
  EXPECT_FALSE(ProgramExists("sh"));
}

}  // namespace
}  // namespace gesture
