#include "pipeline/staging.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>

#include "core/error.h"

namespace gesture::pipeline {
namespace {

namespace fs = std::filesystem;
constexpr const char* kPrefix = ".staging-";

bool ProcessAlive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

}  // namespace

int RemoveStaleStaging(const std::string& output_dir) {
  int removed = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(output_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kPrefix, 0) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + std::string(kPrefix).size(), &end, 10);
    if (end == nullptr || *end != '\0' || pid == ::getpid() || ProcessAlive(pid)) continue;
    std::error_code rm_ec;
    fs::remove_all(entry.path(), rm_ec);
    if (!rm_ec) ++removed;
  }
  return removed;
}

StagingDir::StagingDir(std::string output_dir) : output_dir_(std::move(output_dir)) {
  std::error_code ec;
  fs::create_directories(output_dir_, ec);
  if (ec) throw Error("io.write", "cannot create output folder: " + ec.message(), {.file = output_dir_});
  RemoveStaleStaging(output_dir_);
  path_ = (fs::path(output_dir_) / (kPrefix + std::to_string(::getpid()))).string();
  fs::remove_all(path_, ec);
  fs::create_directory(path_, ec);
  if (ec) throw Error("io.write", "cannot create staging folder: " + ec.message(), {.file = path_});
}

StagingDir::~StagingDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void StagingDir::Commit(const std::vector<std::string>& written, const std::vector<std::string>& known_outputs) {
  for (const std::string& name : written) {
    std::error_code ec;
    fs::rename(fs::path(path_) / name, fs::path(output_dir_) / name, ec);
    if (ec) {
      throw Error("io.write", "cannot move " + name + " into place: " + ec.message(),
                  {.file = (fs::path(output_dir_) / name).string()});
    }
  }
  for (const std::string& name : known_outputs) {
    if (std::find(written.begin(), written.end(), name) != written.end()) continue;
    std::error_code ec;
    fs::remove(fs::path(output_dir_) / name, ec);
  }
  committed_ = true;
}

}  // namespace gesture::pipeline
