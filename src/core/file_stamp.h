// A file's identity for noticing that it changed: existence, size and modification time (ns). Both the studio's
// file watcher and pipeline::RenderResources (reload when a loaded file changed) compare these.
#pragma once

#include <cstdint>
#include <string>

namespace gesture {

struct FileStamp {
  bool exists = false;
  uintmax_t size = 0;
  int64_t mtime_ns = 0;
  bool operator==(const FileStamp&) const = default;
};

// The stamp of `path` now; a missing or unreadable file has exists = false.
FileStamp StampOf(const std::string& path);

}  // namespace gesture
