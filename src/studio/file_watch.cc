#include "studio/file_watch.h"

namespace gesture::studio {

FileWatcher::FileWatcher(FileWatchParams params, OnChange on_change)
    : params_(params), on_change_(std::move(on_change)) {
  if (params_.poll_ms > 0) thread_ = std::thread([this] { Run(); });
}

FileWatcher::~FileWatcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  stop_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void FileWatcher::Watch(const std::vector<std::string>& files) {
  std::map<std::string, FileStamp> stamps;
  for (const std::string& f : files) stamps[f] = StampOf(f);
  std::lock_guard<std::mutex> lock(mutex_);
  baseline_ = std::move(stamps);
  pending_.clear();
}

std::vector<std::string> FileWatcher::watched() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [path, stamp] : baseline_) out.push_back(path);
  return out;
}

std::vector<std::string> FileWatcher::PollOnce() {
  std::vector<std::string> settled;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::map<std::string, FileStamp> changed;
    for (const auto& [path, stamp] : baseline_) {
      const FileStamp now = StampOf(path);
      if (!(now == stamp)) changed[path] = now;
    }
    // Report once the changed set and its stamps held still for a poll.
    if (!changed.empty() && changed == pending_) {
      for (const auto& [path, stamp] : changed) {
        baseline_[path] = stamp;
        settled.push_back(path);
      }
      pending_.clear();
    } else {
      pending_ = std::move(changed);
    }
  }
  if (!settled.empty() && on_change_) on_change_(settled);
  return settled;
}

void FileWatcher::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    stop_cv_.wait_for(lock, std::chrono::milliseconds(params_.poll_ms), [&] { return stopping_; });
    if (stopping_) break;
    lock.unlock();
    PollOnce();
    lock.lock();
  }
}

}  // namespace gesture::studio
