#include "sim/scene_files.h"

#include <filesystem>
#include <functional>
#include <regex>
#include <set>

#include "core/error.h"
#include "core/file_util.h"

namespace gesture::sim {
namespace {

namespace fs = std::filesystem;

std::string Attribute(const std::string& attributes, const std::string& name) {
  const std::regex pattern("(^|\\s)" + name + "\\s*=\\s*(\"([^\"]*)\"|'([^']*)')");
  std::smatch m;
  if (!std::regex_search(attributes, m, pattern)) return "";
  return m[3].matched ? m[3].str() : m[4].str();
}

std::string WithoutComments(std::string text) {
  for (size_t begin = text.find("<!--"); begin != std::string::npos; begin = text.find("<!--", begin)) {
    const size_t end = text.find("-->", begin);
    text.erase(begin, end == std::string::npos ? std::string::npos : end + 3 - begin);
  }
  return text;
}

bool IsFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

}  // namespace

std::vector<std::string> SceneFiles(const std::string& scene_path) {
  const fs::path root = fs::path(scene_path).parent_path();
  std::vector<std::string> files;
  std::set<std::string> listed;
  auto list = [&](const fs::path& path) {
    const std::string normal = path.lexically_normal().string();
    if (!listed.insert(normal).second) return false;
    files.push_back(normal);
    return true;
  };
  std::string meshdir, texturedir;
  std::vector<std::pair<std::string, std::string>> assets;  // (element, file attribute)
  std::function<void(const fs::path&)> read = [&](const fs::path& path) {
    if (!list(path)) return;  // an include cycle is MuJoCo's error to report
    std::string text;
    try {
      text = WithoutComments(ReadFile(path.string()));
    } catch (const Error&) {
      return;
    }
    static const std::regex kElement("<\\s*([A-Za-z_][A-Za-z0-9_]*)([^>]*)>");
    for (std::sregex_iterator it(text.begin(), text.end(), kElement), end; it != end; ++it) {
      const std::string element = (*it)[1].str(), attributes = (*it)[2].str();
      if (element == "compiler") {
        if (std::string dir = Attribute(attributes, "meshdir"); !dir.empty()) meshdir = dir;
        if (std::string dir = Attribute(attributes, "texturedir"); !dir.empty()) texturedir = dir;
        continue;
      }
      const std::string file = Attribute(attributes, "file");
      if (file.empty()) continue;
      if (element == "include") {
        const fs::path included = fs::path(file).is_absolute() ? fs::path(file) : root / file;
        if (IsFile(included)) read(included);
      } else {
        assets.emplace_back(element, file);
      }
    }
  };
  read(scene_path);
  for (const auto& [element, file] : assets) {
    const std::string& dir = element == "mesh" || element == "skin"        ? meshdir
                             : element == "texture" || element == "hfield" ? texturedir
                                                                           : std::string();
    for (const fs::path& candidate : {fs::path(file).is_absolute() ? fs::path(file) : root / dir / file, root / file}) {
      if (IsFile(candidate)) {
        list(candidate);
        break;
      }
    }
  }
  return files;
}

}  // namespace gesture::sim
