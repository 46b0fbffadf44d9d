// What the studio may read and write: files inside its roots (the data root, the output folder, the folder of the
// --mapping it was started with, and any --root). A path from a request is resolved (relative ones against the
// data root), made canonical (symbolic links and ".." resolved) and must lie inside a root; anything else is
// Error "studio.path", answered 403.
//
//   PathPolicy paths({DataRoot(), "renders/studio"});
//   std::string mapping = paths.Resolve("animations/library.json", "mapping");  // absolute, inside a root
#pragma once

#include <string>
#include <vector>

namespace gesture::studio {

class PathPolicy {
 public:
  // Roots that do not exist yet are created (the output folder) or skipped when they cannot be.
  explicit PathPolicy(std::vector<std::string> roots);

  // The canonical absolute path of `path`, which need not exist (its folder is resolved). Throws Error
  // "studio.path" (field `field`) when it lies outside every root or is empty.
  std::string Resolve(const std::string& path, const std::string& field) const;
  bool Contains(const std::string& canonical_path) const;
  const std::vector<std::string>& roots() const { return roots_; }

 private:
  std::vector<std::string> roots_;  // canonical, without a trailing slash
};

// `relative` (a file name from a URL, such as "A/video.mp4") inside `folder`: no empty part, no "." or "..",
// no part starting with '.', no backslash or NUL. Throws Error "studio.path" (field "path") otherwise.
std::string JoinSafeRelative(const std::string& folder, const std::string& relative);

// JoinSafeRelative, then made canonical: a link inside `folder` that leads out of it is refused too. Throws Error
// "studio.path" (field "path"); the file need not exist.
std::string ResolveInsideFolder(const std::string& folder, const std::string& relative);

}  // namespace gesture::studio
