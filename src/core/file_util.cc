#include "core/file_util.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace gesture {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("io.read", std::string("cannot open file: ") + std::strerror(errno), {.file = path});
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string TempPathFor(const std::string& path) { return path + ".tmp-" + std::to_string(::getpid()); }

void CommitTempFile(const std::string& temp_path, const std::string& final_path) {
  if (std::rename(temp_path.c_str(), final_path.c_str()) != 0) {
    int err = errno;
    std::remove(temp_path.c_str());
    throw Error("io.write", std::string("cannot rename temporary file into place: ") + std::strerror(err),
                {.file = final_path});
  }
}

void WriteFileAtomic(const std::string& path, const std::string& contents) {
  const std::string temp = TempPathFor(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw Error("io.write", std::string("cannot create file: ") + std::strerror(errno), {.file = path});
    }
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      std::remove(temp.c_str());
      throw Error("io.write", "write failed (disk full?)", {.file = path});
    }
  }
  CommitTempFile(temp, path);
}

int LineOfOffset(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

}  // namespace gesture
