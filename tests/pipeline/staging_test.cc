#include "pipeline/staging.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/file_util.h"
#include "support/temp_dir.h"

namespace gesture::pipeline {
namespace {

namespace fs = std::filesystem;

TEST(StagingTest, CommitMovesWrittenFilesAndRemovesOutputsThisRunDidNotWrite) {
  const std::string out = testing::TempDir("pipeline");
  WriteFileAtomic(out + "/video.mp4", "old video");
  WriteFileAtomic(out + "/timing.json", "old timing");
  WriteFileAtomic(out + "/notes.txt", "the user's own file");
  {
    StagingDir staging(out);
    WriteFileAtomic(staging.path() + "/timing.json", "new timing");
    EXPECT_EQ(ReadFile(out + "/timing.json"), "old timing") << "nothing changes before Commit";
    staging.Commit({"timing.json"}, {"timing.json", "video.mp4"});
  }
  EXPECT_EQ(ReadFile(out + "/timing.json"), "new timing");
  EXPECT_FALSE(fs::exists(out + "/video.mp4")) << "a stale output of an earlier run must not stay beside new ones";
  EXPECT_EQ(ReadFile(out + "/notes.txt"), "the user's own file");
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_EQ(entry.path().filename().string().rfind(".staging-", 0), std::string::npos) << entry.path();
  }
}

TEST(StagingTest, AFailedRunLeavesTheFolderAsItWas) {
  const std::string out = testing::TempDir("pipeline");
  WriteFileAtomic(out + "/timing.json", "old timing");
  try {
    StagingDir staging(out);
    WriteFileAtomic(staging.path() + "/timing.json", "half a run");
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(ReadFile(out + "/timing.json"), "old timing");
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(out)) ++entries;
  EXPECT_EQ(entries, 1) << "the staging folder is removed";
}

TEST(StagingTest, StagingFoldersOfDeadProcessesAreRemovedAndLiveOnesKept) {
  const std::string out = testing::TempDir("pipeline");
  // pid 2^22 + 1 is above Linux's default pid_max, so no process has it.
  fs::create_directories(out + "/.staging-4194305");
  WriteFileAtomic(out + "/.staging-4194305/video.mp4.tmp-4194305", "killed run");
  fs::create_directories(out + "/.staging-1");  // init is alive
  EXPECT_EQ(RemoveStaleStaging(out), 1);
  EXPECT_FALSE(fs::exists(out + "/.staging-4194305"));
  EXPECT_TRUE(fs::exists(out + "/.staging-1"));
}

}  // namespace
}  // namespace gesture::pipeline
