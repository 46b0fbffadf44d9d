#include "batch/output_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.h"

namespace gesture::batch {
namespace {

namespace fs = std::filesystem;

bool AllDigits(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

// ".staging-<pid>" (pipeline/staging.h) or "<name>.tmp-<pid>" (core/file_util.h's atomic writes).
bool IsLeftover(const std::string& name) {
  if (name.rfind(".staging-", 0) == 0) return AllDigits(name.substr(9));
  const size_t tmp = name.rfind(".tmp-");
  return tmp != std::string::npos && tmp > 0 && AllDigits(name.substr(tmp + 5));
}

int RemoveLeftoversIn(const fs::path& dir) {
  int removed = 0;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  std::vector<fs::path> doomed;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    if (IsLeftover(entry.path().filename().string())) doomed.push_back(entry.path());
  }
  for (const fs::path& p : doomed) {
    std::error_code rm;
    fs::remove_all(p, rm);
    if (!rm) ++removed;
  }
  return removed;
}

}  // namespace

OutputFolderLock::OutputFolderLock(const std::string& output_dir) {
  const std::string path = (fs::path(output_dir) / kLockFile).string();
  // O_CLOEXEC: a helper program (ffmpeg) must not keep the folder locked; forked render processes keep it.
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("io.write", std::string("cannot create the batch lock: ") + std::strerror(errno), {.file = path});
  int rc;
  do {
    rc = ::flock(fd_, LOCK_EX | LOCK_NB);
  } while (rc != 0 && errno == EINTR);
  if (rc != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      throw Error("batch.locked",
                  "another gesture batch is running into this folder (it holds " + path +
                      "); wait for it to end, or give another -o",
                  {.file = output_dir});
    }
    throw Error("io.write", std::string("cannot lock the batch lock: ") + std::strerror(err), {.file = path});
  }
}

OutputFolderLock::~OutputFolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

int RemoveLeftovers(const std::string& output_dir, const std::vector<std::string>& item_ids) {
  int removed = RemoveLeftoversIn(output_dir);
  for (const std::string& id : item_ids) removed += RemoveLeftoversIn(fs::path(output_dir) / id);
  return removed;
}

}  // namespace gesture::batch
