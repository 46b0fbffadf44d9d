#include "core/file_util.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/error.h"
#include "core/fd_io.h"
#include "core/format.h"

namespace gesture {

namespace {

// Closes the descriptor on every path out of ReadFile.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

std::string KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a pipe (FIFO)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// A path shown in a message with its NUL bytes visible ("a\0b"), so the message itself stays one string.
std::string ShownPath(const std::string& path) {
  std::string shown;
  for (char c : path) shown += c == '\0' ? std::string("\\0") : std::string(1, c);
  return shown;
}

}  // namespace

std::string FormatByteSize(std::uint64_t bytes) {
  if (bytes < 1024) return std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes");
  const char* units[] = {"KiB", "MiB", "GiB", "TiB"};
  double value = static_cast<double>(bytes) / 1024.0;
  int unit = 0;
  while (value >= 1024.0 && unit < 3) {
    value /= 1024.0;
    ++unit;
  }
  return FormatNumber(value, 4) + " " + units[unit];
}

std::string ReadFile(const std::string& path, std::uint64_t max_bytes) {
  if (path.find('\0') != std::string::npos) {
    throw Error("io.read", "the path contains a NUL byte; a path must not", {.file = ShownPath(path)});
  }
  // O_NONBLOCK so that opening a FIFO without a writer returns at once instead of waiting; cleared below.
  FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) throw Error("io.read", std::string("cannot open file: ") + std::strerror(errno), {.file = path});
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    throw Error("io.read", std::string("cannot stat file: ") + std::strerror(errno), {.file = path});
  }
  if (!S_ISREG(st.st_mode)) {
    throw Error("io.read", "is " + KindOf(st.st_mode) + ", expected a regular file", {.file = path});
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    throw Error(
        "io.read",
        "file is " + FormatByteSize(size) + ", more than the " + FormatByteSize(max_bytes) + " this input may be",
        {.file = path});
  }
  ::fcntl(fd.get(), F_SETFL, ::fcntl(fd.get(), F_GETFL) & ~O_NONBLOCK);
  std::string data;
  data.resize(static_cast<size_t>(size));
  size_t done = 0;
  while (true) {
    if (done == data.size()) {
      // the file may have grown since fstat: read on, within the limit
      if (data.size() >= max_bytes) {
        char probe = 0;
        const ssize_t extra = ::read(fd.get(), &probe, 1);
        if (extra > 0) {
          throw Error("io.read", "file grew past the " + FormatByteSize(max_bytes) + " this input may be",
                      {.file = path});
        }
        break;
      }
      data.resize(static_cast<size_t>(std::min<std::uint64_t>(max_bytes, data.size() + 65536)));
    }
    const ssize_t n = ::read(fd.get(), data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error("io.read", std::string("read failed: ") + std::strerror(errno), {.file = path});
    }
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  data.resize(done);
  return data;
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

namespace {

[[noreturn]] void ThrowWriteFailed(int err, const std::string& path) {
  throw Error("io.write", std::string("write failed: ") + std::strerror(err), {.file = path});
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& contents) {
  if (path.find('\0') != std::string::npos) {
    throw Error("io.write", "the path contains a NUL byte; a path must not", {.file = ShownPath(path)});
  }
  struct stat existing {};
  const bool exists = ::stat(path.c_str(), &existing) == 0;
  if (exists && S_ISDIR(existing.st_mode)) throw Error("io.write", "is a folder, expected a file path", {.file = path});
  // A device or pipe (/dev/full, a FIFO) cannot be replaced by a rename: renaming over it would replace the device
  // node itself (as root) and the reader on the other end would never see the data. Nor can the links /dev/stdout
  // and /proc/self/fd/N when they lead to a regular file (standard output redirected to a file). Write into them,
  // appending (so what the program wrote to that stream before stays), checking every write and the close.
  struct stat link {};
  const bool is_link = exists && ::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode);
  const bool stream_link = is_link && (path.rfind("/dev/", 0) == 0 || path.rfind("/proc/", 0) == 0);
  if (exists && (!S_ISREG(existing.st_mode) || stream_link)) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd < 0) {
      throw Error("io.write", std::string("cannot open for writing: ") + std::strerror(errno), {.file = path});
    }
    int err = WriteAllToFd(fd, contents.data(), contents.size());
    if (::close(fd) != 0 && err == 0) err = errno;
    if (err != 0) ThrowWriteFailed(err, path);
    return;
  }
  // A link to a regular file: replace the file it names and keep the link.
  if (is_link) {
    char resolved[PATH_MAX];
    if (::realpath(path.c_str(), resolved) != nullptr) {
      WriteFileAtomic(resolved, contents);
      return;
    }
  }
  const std::string temp = TempPathFor(path);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw Error("io.write", std::string("cannot create file: ") + std::strerror(errno), {.file = path});
  int err = WriteAllToFd(fd, contents.data(), contents.size());
  // close() reports the errors of writes a network or quota-limited file system delayed
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    std::remove(temp.c_str());
    ThrowWriteFailed(err, path);
  }
  CommitTempFile(temp, path);
}

int LineOfOffset(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

}  // namespace gesture
