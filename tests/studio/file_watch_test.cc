#include "studio/file_watch.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "support/temp_dir.h"

namespace gesture::studio {
namespace {

TEST(FileWatchTest, ReportsAChangeOnceItHasSettled) {
  const std::string dir = testing::TempDir("studio");
  const std::string a = dir + "/a.json", b = dir + "/b.json";
  testing::WriteBytes(a, "{}");
  testing::WriteBytes(b, "{}");
  std::vector<std::string> reported;
  FileWatcher watcher({.poll_ms = 0}, [&](const std::vector<std::string>& changed) { reported = changed; });
  watcher.Watch({a, b});
  EXPECT_TRUE(watcher.PollOnce().empty());
  testing::WriteBytes(a, "{\"x\": 1}");
  EXPECT_TRUE(watcher.PollOnce().empty());  // seen, not yet settled
  EXPECT_EQ(watcher.PollOnce(), std::vector<std::string>{a});
  EXPECT_EQ(reported, std::vector<std::string>{a});
  EXPECT_TRUE(watcher.PollOnce().empty());  // reported once
}

TEST(FileWatchTest, AFileThatKeepsChangingIsReportedWhenItStops) {
  const std::string dir = testing::TempDir("studio");
  const std::string a = dir + "/a.json";
  testing::WriteBytes(a, "1");
  FileWatcher watcher({.poll_ms = 0}, nullptr);
  watcher.Watch({a});
  testing::WriteBytes(a, "12");
  EXPECT_TRUE(watcher.PollOnce().empty());
  testing::WriteBytes(a, "123");
  EXPECT_TRUE(watcher.PollOnce().empty());  // still being written
  EXPECT_EQ(watcher.PollOnce().size(), 1u);
}

TEST(FileWatchTest, ARemovedFileIsAChangeAndWatchResetsTheBaseline) {
  const std::string dir = testing::TempDir("studio");
  const std::string a = dir + "/a.json";
  testing::WriteBytes(a, "1");
  FileWatcher watcher({.poll_ms = 0}, nullptr);
  watcher.Watch({a});
  std::filesystem::remove(a);
  watcher.PollOnce();
  EXPECT_EQ(watcher.PollOnce(), std::vector<std::string>{a});
  testing::WriteBytes(a, "22");
  watcher.Watch({a});  // the new state is the baseline
  watcher.PollOnce();
  EXPECT_TRUE(watcher.PollOnce().empty());
  EXPECT_EQ(watcher.watched(), std::vector<std::string>{a});
}

TEST(FileWatchTest, ItsOwnThreadCallsBack) {
  const std::string dir = testing::TempDir("studio");
  const std::string a = dir + "/a.json";
  testing::WriteBytes(a, "1");
  std::atomic<int> calls{0};
  FileWatcher watcher({.poll_ms = 10}, [&](const std::vector<std::string>&) { ++calls; });
  watcher.Watch({a});
  testing::WriteBytes(a, "22");
  for (int i = 0; i < 300 && calls == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace gesture::studio
