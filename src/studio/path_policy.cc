#include "studio/path_policy.h"

#include <filesystem>
#include <system_error>

#include "core/error.h"
#include "core/paths.h"

namespace gesture::studio {
namespace fs = std::filesystem;

namespace {

bool IsInside(const std::string& path, const std::string& root) {
  return path == root || (path.size() > root.size() && path.compare(0, root.size(), root) == 0 &&
                          (root.back() == '/' || path[root.size()] == '/'));
}

}  // namespace

PathPolicy::PathPolicy(std::vector<std::string> roots) {
  for (const std::string& root : roots) {
    if (root.empty()) continue;
    std::error_code ec;
    fs::create_directories(root, ec);
    const fs::path canonical = fs::canonical(root, ec);
    if (ec) continue;
    roots_.push_back(canonical.string());
  }
}

bool PathPolicy::Contains(const std::string& canonical_path) const {
  for (const std::string& root : roots_)
    if (IsInside(canonical_path, root)) return true;
  return false;
}

std::string PathPolicy::Resolve(const std::string& path, const std::string& field) const {
  if (path.empty()) throw Error("studio.path", "empty path", {.field = field});
  if (path.find('\0') != std::string::npos)
    throw Error("studio.path", "the path contains a NUL character", {.field = field});
  const fs::path given = fs::path(path).is_absolute() ? fs::path(path) : fs::path(DataPath(path));
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(given, ec);
  if (ec) throw Error("studio.path", "cannot resolve '" + path + "': " + ec.message(), {.field = field});
  if (!Contains(canonical.string())) {
    std::string list;
    for (const std::string& r : roots_) list += (list.empty() ? "" : ", ") + r;
    throw Error(
        "studio.path",
        "'" + path + "' is outside the studio's roots (" + list + "); start it with --root to allow another folder",
        {.field = field});
  }
  return canonical.string();
}

std::string JoinSafeRelative(const std::string& folder, const std::string& relative) {
  if (relative.empty() || relative.find('\0') != std::string::npos || relative.find('\\') != std::string::npos)
    throw Error("studio.path", "bad file name '" + relative + "'", {.field = "path"});
  size_t start = 0;
  while (start <= relative.size()) {
    const size_t slash = relative.find('/', start);
    const std::string part = relative.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (part.empty() || part[0] == '.')
      throw Error("studio.path", "bad file name '" + relative + "' (empty, '.' or '..' part, or a hidden file)",
                  {.field = "path"});
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return folder + "/" + relative;
}

std::string ResolveInsideFolder(const std::string& folder, const std::string& relative) {
  const std::string joined = JoinSafeRelative(folder, relative);
  std::error_code ec;
  const std::string canonical_folder = fs::weakly_canonical(folder, ec).string();
  const std::string canonical = ec ? std::string() : fs::weakly_canonical(joined, ec).string();
  if (ec || canonical == canonical_folder || !IsInside(canonical, canonical_folder))
    throw Error("studio.path", "'" + relative + "' leads outside its folder", {.field = "path"});
  return canonical;
}

}  // namespace gesture::studio
