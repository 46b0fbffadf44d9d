// Watches a set of files for changes by polling their size and modification time (no inotify: an editor that
// saves by rename, a file on a network share and a file that vanishes are all seen the same way). A change is
// reported once the files have stayed unchanged for one more poll, so an editor's save in several writes gives
// one callback.
//
//   FileWatcher watcher({.poll_ms = 250}, [](const std::vector<std::string>& changed) { ReRender(changed); });
//   watcher.Watch({"animations/library.json", "animations/joy_high.json"});
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/file_stamp.h"

namespace gesture::studio {

struct FileWatchParams {
  int poll_ms = 250;
};

class FileWatcher {
 public:
  using OnChange = std::function<void(const std::vector<std::string>& changed)>;
  FileWatcher(FileWatchParams params, OnChange on_change);
  ~FileWatcher();
  FileWatcher(const FileWatcher&) = delete;
  FileWatcher& operator=(const FileWatcher&) = delete;

  // Replaces the watched set; their current state is the baseline (no callback for it).
  void Watch(const std::vector<std::string>& files);
  std::vector<std::string> watched() const;
  // Polls once on the caller's thread (tests); returns the files reported.
  std::vector<std::string> PollOnce();

 private:
  void Run();

  const FileWatchParams params_;
  const OnChange on_change_;
  mutable std::mutex mutex_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
  std::map<std::string, FileStamp> baseline_;  // what the last callback (or Watch) saw
  std::map<std::string, FileStamp> pending_;   // changed files seen on the previous poll, waiting to settle
  std::thread thread_;
};

}  // namespace gesture::studio
