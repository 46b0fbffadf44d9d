#include "core/paths.h"

#include <cstdlib>
#include <filesystem>

namespace gesture {

std::string DataRoot() {
  if (const char* env = std::getenv("GESTURE_ROOT"); env != nullptr && env[0] != '\0') return env;
  return GESTURE_DATA_ROOT;
}

std::string DataPath(const std::string& relative) { return DataRoot() + "/" + relative; }

std::string DataRelativePath(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) return path;
  std::error_code ec;
  const fs::path root = fs::absolute(DataRoot(), ec).lexically_normal();
  const fs::path full = fs::absolute(path, ec).lexically_normal();
  if (ec) return path;
  const fs::path relative = full.lexically_relative(root);
  if (relative.empty() || *relative.begin() == "..") return path;
  return relative.string();
}

std::string RobotUrdfPath(const std::string& robot_folder) {
  const std::filesystem::path folder = std::filesystem::path(robot_folder).lexically_normal();
  const std::string name = (folder.has_filename() ? folder : folder.parent_path()).filename().string();
  return (folder / (name + ".urdf")).lexically_normal().string();
}

}  // namespace gesture
