#include "animation/lint.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "animation/library.h"
#include "animation/robot_limits.h"
#include "animation/validate.h"
#include "core/file_util.h"
#include "core/paths.h"

namespace gesture::animation {
namespace {

namespace fs = std::filesystem;

// The library indexes and the clip files of a folder, each sorted by path.
struct AnimationFiles {
  std::vector<std::string> indexes, clips;
};

AnimationFiles SortAnimationFiles(const std::string& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".json" && entry.path().string().find(".schema.json") == std::string::npos)
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  AnimationFiles out;
  for (const auto& f : files) {
    std::string text;
    try {
      text = ReadFile(f.string());
    } catch (const Error&) {
      out.clips.push_back(f.string());  // reported by the clip check
      continue;
    }
    (IsLibraryIndex(text) ? out.indexes : out.clips).push_back(f.string());
  }
  return out;
}

}  // namespace

size_t LintResult::IssueCount() const {
  size_t n = 0;
  for (const LintSection& s : sections) n += s.issues.size();
  return n;
}

size_t LintResult::WarningCount() const {
  size_t n = 0;
  for (const LintSection& s : sections) n += s.warnings.size();
  return n;
}

std::string LintParams::RobotsDir() const { return robots_dir.empty() ? DataPath("robots") : robots_dir; }

std::string LintParams::RobotUrdf() const {
  return urdf.empty() ? (fs::path(RobotsDir()) / "haru" / "haru.urdf").string() : urdf;
}

std::string LintParams::AnimationsDir() const {
  return animations_dir.empty() ? DataPath("animations") : animations_dir;
}

LintResult LintRobots(const LintParams& params) {
  LintResult out;
  std::set<std::string> urdfs = {params.RobotUrdf()};
  const std::string robots_dir = params.RobotsDir();
  if (fs::is_directory(robots_dir))
    for (const auto& entry : fs::directory_iterator(robots_dir)) {
      const fs::path candidate = RobotUrdfPath(entry.path().string());
      if (entry.is_directory() && fs::exists(candidate)) urdfs.insert(candidate.string());
    }
  for (const auto& path : urdfs) {
    LintSection s{"robot " + path, "", {}};
    try {
      auto robot = LoadRobotLimits(path);
      s.summary = std::to_string(robot.joints.size()) + " movable joints";
    } catch (const Error& e) {
      s.issues.push_back(e);
    }
    out.sections.push_back(std::move(s));
  }
  return out;
}

LintResult LintAnimations(const LintParams& params) {
  LintResult out;
  RobotLimits robot;
  try {
    robot = LoadRobotLimits(params.RobotUrdf());
  } catch (const Error& e) {
    out.sections.push_back({"animations", "robot unreadable", {e}});
    return out;
  }
  AnimationFiles files;
  if (!params.mapping.empty()) {
    files.indexes.push_back(params.mapping);
  } else {
    const std::string dir = params.AnimationsDir();
    if (!fs::is_directory(dir)) throw Error("lint.usage", "not a folder", {.file = dir, .field = "animations_dir"});
    files = SortAnimationFiles(dir);
    if (files.indexes.empty())
      out.sections.push_back(
          {"animations " + dir,
           "",
           {Error("lint.no_library", "no library index (\"format\": \"gesture-library/1\") in this folder",
                  {.file = dir})}});
  }
  std::set<std::string> used;
  for (const auto& index : files.indexes) {
    auto report = LintLibrary(index, robot);
    out.sections.push_back({"library " + index,
                            std::to_string(report.clip_count) + " clips, " + std::to_string(report.entry_count) +
                                " (emotion, bin) entries, " + std::to_string(report.variant_count) + " variants",
                            report.issues, report.notes, report.warnings});
    // clips the index uses are not linted twice
    for (const auto& path : report.clip_files) used.insert(fs::path(path).lexically_normal().string());
  }
  LintSection loose{"clips not in any index", "", {}};
  size_t n = 0;
  for (const auto& path : files.clips) {
    if (used.count(fs::path(path).lexically_normal().string())) continue;
    ++n;
    try {
      auto issues = ValidateClip(LoadClip(path), robot);
      loose.issues.insert(loose.issues.end(), issues.begin(), issues.end());
    } catch (const Error& e) {
      loose.issues.push_back(e);
    }
  }
  loose.summary = std::to_string(n) + " clips";
  if (n > 0 || !loose.issues.empty()) out.sections.push_back(std::move(loose));
  return out;
}

}  // namespace gesture::animation
