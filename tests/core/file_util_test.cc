#include "core/file_util.h"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>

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

// The error ReadFile/WriteFileAtomic throw for `call`, or a failure when none is thrown.
template <typename F>
Error ErrorOf(F call) {
  try {
    call();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error thrown";
  return Error("none", "");
}

TEST(FileUtilTest, DevicesAreRefusedInsteadOfReadForever) {
  // /dev/zero never ends and /dev/urandom neither: read as a clip they grew memory without bound
  for (const char* device : {"/dev/zero", "/dev/urandom", "/dev/null"}) {
    const Error e = ErrorOf([&] { ReadFile(device); });
    EXPECT_EQ(e.id(), "io.read") << device;
    EXPECT_EQ(e.where().file, device);
    EXPECT_EQ(e.message(), "is a character device, expected a regular file") << device;
  }
  EXPECT_EQ(ErrorOf([] { ReadFile("/tmp"); }).message(), "is a folder, expected a regular file");
}

TEST(FileUtilTest, FifoIsRefusedWithoutWaitingForAWriter) {
  const auto dir = std::filesystem::temp_directory_path() / ("gesture_fifo_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string fifo = (dir / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(ErrorOf([&] { ReadFile(fifo); }).message(), "is a pipe (FIFO), expected a regular file");
  std::filesystem::remove_all(dir);
}

TEST(FileUtilTest, PathWithNulIsRefusedNotTruncated) {
  const auto dir = std::filesystem::temp_directory_path() / ("gesture_nul_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string real = (dir / "a").string();
  WriteFileAtomic(real, "the file before the NUL");
  const std::string with_nul = real + std::string(1, '\0') + "b.json";
  const Error e = ErrorOf([&] { ReadFile(with_nul); });
  EXPECT_EQ(e.id(), "io.read");
  EXPECT_EQ(e.message(), "the path contains a NUL byte; a path must not");
  EXPECT_EQ(e.where().file, real + "\\0b.json");
  EXPECT_EQ(ErrorOf([&] { WriteFileAtomic(with_nul, "x"); }).id(), "io.write");
  EXPECT_EQ(ReadFile(real), "the file before the NUL");
  std::filesystem::remove_all(dir);
}

TEST(FileUtilTest, SizeLimitIsCheckedBeforeReading) {
  const auto dir = std::filesystem::temp_directory_path() / ("gesture_limit_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "big.txt").string();
  WriteFileAtomic(path, std::string(2048, 'x'));
  EXPECT_EQ(ReadFile(path, 2048).size(), 2048u);
  const Error e = ErrorOf([&] { ReadFile(path, 1024); });
  EXPECT_EQ(e.id(), "io.read");
  EXPECT_EQ(e.message(), "file is 2 KiB, more than the 1 KiB this input may be");
  std::filesystem::remove_all(dir);
}

TEST(FileUtilTest, ProcFilesWithoutASizeAreReadWhole) {
  // /proc reports size 0 for files that hold text: the read goes on to the end
  EXPECT_NE(ReadFile("/proc/self/status").find("Name:"), std::string::npos);
}

TEST(FileUtilTest, FullDiskIsAWriteErrorAndLeavesTheDeviceInPlace) {
  // renaming a temporary over /dev/full would have replaced the device node (as root) and reported success
  const Error e = ErrorOf([] { WriteFileAtomic("/dev/full", "stats"); });
  EXPECT_EQ(e.id(), "io.write");
  EXPECT_EQ(e.message(), "write failed: No space left on device");
  struct stat st {};
  ASSERT_EQ(::stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  WriteFileAtomic("/dev/null", "discarded");
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(ErrorOf([] { WriteFileAtomic("/tmp", "x"); }).message(), "is a folder, expected a file path");
}

TEST(FileUtilTest, WritingThroughALinkReplacesTheFileAndKeepsTheLink) {
  const auto dir = std::filesystem::temp_directory_path() / ("gesture_link_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string target = (dir / "real.json").string(), link = (dir / "link.json").string();
  WriteFileAtomic(target, "old");
  std::filesystem::create_symlink(target, link);
  WriteFileAtomic(link, "new");
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(ReadFile(target), "new");
  std::filesystem::remove_all(dir);
}

TEST(FileUtilTest, RegularFilesUnderDevAreStillReplacedWhole) {
  // /dev/shm is a folder of regular files: a shorter rewrite must not keep the old tail (it is not a device)
  if (!std::filesystem::is_directory("/dev/shm")) GTEST_SKIP() << "no /dev/shm";
  const std::string path = "/dev/shm/gesture_file_util_test_" + std::to_string(::getpid());
  WriteFileAtomic(path, "a longer first version");
  WriteFileAtomic(path, "short");
  EXPECT_EQ(ReadFile(path), "short");
  std::filesystem::remove(path);
}

TEST(FileUtilTest, ByteSizes) {
  EXPECT_EQ(FormatByteSize(1), "1 byte");
  EXPECT_EQ(FormatByteSize(1023), "1023 bytes");
  EXPECT_EQ(FormatByteSize(1536), "1.5 KiB");
  EXPECT_EQ(FormatByteSize(kMaxInputFileBytes), "256 MiB");
  EXPECT_EQ(FormatByteSize(kMaxDataFileBytes), "4 GiB");
}

TEST(FileUtilTest, LineOfOffset) {
  EXPECT_EQ(LineOfOffset("a\nb\nc", 0), 1);
  EXPECT_EQ(LineOfOffset("a\nb\nc", 2), 2);
  EXPECT_EQ(LineOfOffset("a\nb\nc", 4), 3);
  EXPECT_EQ(LineOfOffset("a\nb\nc", 100), 3);
}

}  // namespace
}  // namespace gesture
