// Shared by the libFuzzer targets in this folder (docs/reliability.md). Each target feeds the bytes to one parser
// the way its file loader would, then uses the result a little the way the program does. A gesture::Error is the
// parser rejecting the input cleanly, so it is caught; anything else escaping (a std exception from a library, a
// sanitizer report, a timeout, running out of memory) is a finding that libFuzzer reports as a crash.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace gesture::fuzz {

inline std::string Bytes(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs fn, swallowing only the project's own clean rejections.
template <typename Fn>
void RejectsCleanly(Fn&& fn) {
  try {
    fn();
  } catch (const gesture::Error&) {
  }
}

// For readers that take only a path: one scratch folder per process (removed at exit) where each input is written
// to `name` before the reader opens it. In memory (/dev/shm) where there is one: on ext4, a file truncated and
// written again is flushed to disk on close (auto_da_alloc), which made such a target wait ~5 ms per input.
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& name) {
    std::error_code ec;
    const std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : std::filesystem::temp_directory_path();
    dir_ = (base / ("gesture-fuzz-" + std::to_string(getpid()))).string();
    std::filesystem::create_directories(dir_);
    path_ = dir_ + "/" + name;
  }
  ~ScratchFile() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  const std::string& Write(const uint8_t* data, size_t size) const {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path_;
  }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_, path_;
};

}  // namespace gesture::fuzz
