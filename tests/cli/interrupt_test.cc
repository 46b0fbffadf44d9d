// SIGINT and SIGTERM during a render: ffmpeg is stopped, no temporary or staging folder stays behind, the
// folder keeps what it held before, and the exit status is 128 + signal.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "core/file_util.h"
#include "support/temp_dir.h"

namespace gesture {
namespace {

namespace fs = std::filesystem;

// True once the render is encoding: its staging folder holds the video temporary.
bool Encoding(const fs::path& out) {
  std::error_code ec;
  for (const auto& entry : fs::recursive_directory_iterator(out, ec)) {
    if (entry.path().filename().string().find("video.mp4.tmp-") == 0) return true;
  }
  return false;
}

void ExpectCleanStop(int signo, int expected_status) {
  const fs::path out = testing::TempDir("cli");
  WriteFileAtomic((out / "timing.json").string(), "previous run");
  const std::string text =
      "We walked along the shore for hours, talking about everything and nothing, until the sun went down "
      "behind the hills and the sky turned orange, then purple, then a deep and quiet blue.";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::setpgid(0, 0);
    execl(GESTURE_BINARY, GESTURE_BINARY, "render", "--text", text.c_str(), "--emotion", "joy", "--model", "baseline",
          "--size", "320x240", "--quality", "review", "-o", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int early_status = 0;
  while (!Encoding(out) && std::chrono::steady_clock::now() < deadline) {
    ASSERT_EQ(::waitpid(child, &early_status, WNOHANG), 0)
        << "the render ended before encoding, status " << early_status;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(Encoding(out)) << "the render never started encoding";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(child, signo);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), expected_status);
  EXPECT_EQ(ReadFile((out / "timing.json").string()), "previous run");
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_EQ(entry.path().filename(), "timing.json") << "left behind: " << entry.path();
  }
}

TEST(InterruptTest, SigintStopsTheRenderCleanlyWithStatus130) { ExpectCleanStop(SIGINT, 130); }
TEST(InterruptTest, SigtermStopsTheRenderCleanlyWithStatus143) { ExpectCleanStop(SIGTERM, 143); }

}  // namespace
}  // namespace gesture
