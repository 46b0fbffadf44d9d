#include "core/file_util.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"

namespace gesture {
namespace {

TEST(FileUtilTest, AtomicWriteReplacesAndLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "gesture_file_util_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "out.txt").string();
  WriteFileAtomic(path, "first");
  WriteFileAtomic(path, "second");
  EXPECT_EQ(ReadFile(path), "second");
  EXPECT_FALSE(std::filesystem::exists(TempPathFor(path)));
  std::filesystem::remove_all(dir);
}

TEST(FileUtilTest, WriteIntoMissingFolderFailsWithPath) {
  try {
    WriteFileAtomic("/nonexistent-folder/x.txt", "data");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "io.write");
    EXPECT_EQ(e.where().file, "/nonexistent-folder/x.txt");
  }
}

TEST(FileUtilTest, ReadMissingFileNamesIt) { EXPECT_THROW(ReadFile("/nonexistent-file"), Error); }

TEST(FileUtilTest, LineOfOffset) {
  EXPECT_EQ(LineOfOffset("a\nb\nc", 0), 1);
  EXPECT_EQ(LineOfOffset("a\nb\nc", 2), 2);
  EXPECT_EQ(LineOfOffset("a\nb\nc", 4), 3);
  EXPECT_EQ(LineOfOffset("a\nb\nc", 100), 3);
}

}  // namespace
}  // namespace gesture
