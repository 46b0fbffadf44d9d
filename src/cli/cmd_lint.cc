// gesture lint: validates the robot description and every animation library (index + clips) against the robot's
// URDF limits; prints a summary and exits non-zero with the list of issues when anything is wrong.
//
// Structure: each check is a function that returns LintSections (what it checked + the issues it found);
// kLintChecks lists them in order; the MuJoCo scene check is compiled in when sim is built (GESTURE_HAVE_SIM).
#include <filesystem>
#include <functional>
#include <iostream>
#include <set>

#include "animation/library.h"
#include "animation/robot_limits.h"
#include "animation/validate.h"
#include "cli/command.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/paths.h"

#ifdef GESTURE_HAVE_SIM
#include <cmath>

#include "sim/sim.h"
#endif

namespace gesture::cli {
namespace {

namespace fs = std::filesystem;

struct LintOptions {
  std::string robots_dir;      // folder with one sub-folder per robot (<name>/<name>.urdf)
  std::string urdf;            // robot the animations are checked against; default <robots>/haru/haru.urdf
  std::string animations_dir;  // every library index and clip in it
  std::string mapping;         // or just this library index
};

struct LintSection {
  std::string what;     // "robot robots/haru/haru.urdf"
  std::string summary;  // "9 movable joints"
  std::vector<Error> issues;
  std::vector<Error> notes;  // printed, but not problems (lint still passes)
};

using LintCheck = std::function<std::vector<LintSection>(const LintOptions&)>;

std::string RobotUrdf(const LintOptions& o) {
  return o.urdf.empty() ? (fs::path(o.robots_dir) / "haru" / "haru.urdf").string() : o.urdf;
}

// Every <robots>/<name>/<name>.urdf loads with urdfdom and has limits on every movable joint.
std::vector<LintSection> LintRobots(const LintOptions& o) {
  std::vector<LintSection> out;
  std::set<std::string> urdfs = {RobotUrdf(o)};
  if (fs::is_directory(o.robots_dir))
    for (const auto& entry : fs::directory_iterator(o.robots_dir)) {
      const fs::path candidate = RobotUrdfPath(entry.path().string());
      if (entry.is_directory() && fs::exists(candidate)) urdfs.insert(candidate.string());
    }
  for (const auto& path : urdfs) {
    LintSection s{"robot " + path, "", {}};
    try {
      auto robot = animation::LoadRobotLimits(path);
      s.summary = std::to_string(robot.joints.size()) + " movable joints";
    } catch (const Error& e) {
      s.issues.push_back(e);
    }
    out.push_back(std::move(s));
  }
  return out;
}

#ifdef GESTURE_HAVE_SIM
// Every <robots>/<name>/scene.xml loads in MuJoCo, holds its home keyframe for 0.5 s without a warning, and has a
// position actuator over the same range for every movable joint of <name>.urdf.
std::vector<LintSection> LintScenes(const LintOptions& o) {
  std::vector<LintSection> out;
  if (!fs::is_directory(o.robots_dir)) return out;
  std::set<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(o.robots_dir)) {
    if (entry.is_directory() && fs::exists(entry.path() / "scene.xml")) folders.insert(entry.path());
  }
  for (const fs::path& folder : folders) {
    const std::string scene = (folder / "scene.xml").string();
    LintSection s{"scene " + scene, "", {}};
    try {
      const sim::SimModel model = sim::SimModel::Load(scene);
      sim::SimState state(model);
      state.ResetToKeyframe("home");
      state.StepFor(0.5);
      state.ThrowIfWarnings();
      const fs::path urdf = RobotUrdfPath(folder.string());
      if (fs::exists(urdf)) {
        for (const auto& limit : animation::LoadRobotLimits(urdf.string()).joints) {
          const Location where{.file = scene, .field = "joint " + limit.name};
          int index = -1;
          try {
            index = model.JointIndex(limit.name);
          } catch (const Error& e) {
            s.issues.emplace_back("lint.mjcf_joint", "URDF joint missing from the MJCF: " + e.message(), where);
            continue;
          }
          const sim::Joint& joint = model.joints()[static_cast<size_t>(index)];
          if (joint.actuator_id < 0)
            s.issues.emplace_back("lint.mjcf_actuator", "no position actuator drives this joint", where);
          if (std::abs(joint.lower - limit.lower) > 1e-6 || std::abs(joint.upper - limit.upper) > 1e-6)
            s.issues.emplace_back("lint.mjcf_range",
                                  "MJCF range [" + std::to_string(joint.lower) + ", " + std::to_string(joint.upper) +
                                      "] differs from the URDF's [" + std::to_string(limit.lower) + ", " +
                                      std::to_string(limit.upper) + "]",
                                  where);
        }
      }
      s.summary = std::to_string(model.joints().size()) + " joints, 0.5 s at home without warnings";
    } catch (const Error& e) {
      s.issues.push_back(e);
    }
    out.push_back(std::move(s));
  }
  return out;
}
#endif

// Library indexes (with all their clips) and any clip file no index uses.
std::vector<LintSection> LintAnimations(const LintOptions& o) {
  std::vector<LintSection> out;
  animation::RobotLimits robot;
  try {
    robot = animation::LoadRobotLimits(RobotUrdf(o));
  } catch (const Error& e) {
    out.push_back({"animations", "robot unreadable", {e}});
    return out;
  }
  std::vector<std::string> indexes, clips;
  if (!o.mapping.empty()) {
    indexes.push_back(o.mapping);
  } else {
    if (!fs::is_directory(o.animations_dir))
      throw Error("lint.usage", "not a folder", {.file = o.animations_dir, .field = "--animations"});
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(o.animations_dir))
      if (entry.path().extension() == ".json" && entry.path().string().find(".schema.json") == std::string::npos)
        files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      std::string text;
      try {
        text = ReadFile(f.string());
      } catch (const Error&) {
        clips.push_back(f.string());  // reported by the clip check
        continue;
      }
      (animation::IsLibraryIndex(text) ? indexes : clips).push_back(f.string());
    }
    if (indexes.empty())
      out.push_back({"animations " + o.animations_dir, "",
                     {Error("lint.no_library", "no library index (\"format\": \"gesture-library/1\") in this folder",
                            {.file = o.animations_dir})}});
  }
  std::set<std::string> used;
  for (const auto& index : indexes) {
    auto report = animation::LintLibrary(index, robot);
    out.push_back({"library " + index,
                   std::to_string(report.clip_count) + " clips, " + std::to_string(report.entry_count) +
                       " (emotion, bin) entries, " + std::to_string(report.variant_count) + " variants",
                   report.issues, report.notes});
    // clips the index uses are not linted twice
    for (const auto& path : report.clip_files) used.insert(fs::path(path).lexically_normal().string());
  }
  LintSection loose{"clips not in any index", "", {}};
  size_t n = 0;
  for (const auto& path : clips) {
    if (used.count(fs::path(path).lexically_normal().string())) continue;
    ++n;
    try {
      auto issues = animation::ValidateClip(animation::LoadClip(path), robot);
      loose.issues.insert(loose.issues.end(), issues.begin(), issues.end());
    } catch (const Error& e) {
      loose.issues.push_back(e);
    }
  }
  loose.summary = std::to_string(n) + " clips";
  if (n > 0 || !loose.issues.empty()) out.push_back(std::move(loose));
  return out;
}

const std::vector<std::pair<const char*, LintCheck>> kLintChecks = {
    {"robots", &LintRobots},
#ifdef GESTURE_HAVE_SIM
    {"scenes", &LintScenes},
#endif
    {"animations", &LintAnimations},
};

void RegisterLint(CLI::App& app) {
  auto options = std::make_shared<LintOptions>();
  options->robots_dir = DataPath("robots");
  options->animations_dir = DataPath("animations");
  CLI::App* cmd = app.add_subcommand(
      "lint", "Validate the robots (URDF limits; each scene.xml loads in MuJoCo, holds its home keyframe without "
              "warnings, and has an actuator over the URDF range for every joint) and the animation libraries "
              "(index + every clip) against the URDF joint limits; prints a summary, exits 1 listing every issue "
              "when something is wrong.");
  cmd->add_option("--robots", options->robots_dir, "Folder of robots (<name>/<name>.urdf); default <root>/robots")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--urdf", options->urdf,
                  "URDF the animations are checked against (default <robots>/haru/haru.urdf)")
      ->check(CLI::ExistingFile);
  auto* animations = cmd->add_option("--animations", options->animations_dir,
                                     "Folder whose library indexes and clips are checked; default <root>/animations");
  auto* mapping = cmd->add_option("--mapping", options->mapping, "Check only this library index file")
                      ->check(CLI::ExistingFile);
  animations->excludes(mapping);
  mapping->excludes(animations);
  cmd->callback([options] {
    size_t issue_count = 0;
    for (const auto& [name, check] : kLintChecks) {
      for (const auto& section : check(*options)) {
        std::cout << (section.issues.empty() ? "ok    " : "FAIL  ") << section.what;
        if (!section.summary.empty()) std::cout << ": " << section.summary;
        if (!section.issues.empty()) std::cout << " (" << section.issues.size() << " issues)";
        std::cout << "\n";
        for (const auto& issue : section.issues) std::cout << "  " << issue.what() << "\n";
        for (const auto& note : section.notes) std::cout << "  note: " << note.what() << "\n";
        issue_count += section.issues.size();
      }
    }
    if (issue_count > 0)
      throw Error("lint.failed", std::to_string(issue_count) + " issue(s); see the list above");
    std::cout << "lint: no issues\n";
  });
}

const Registrar kRegistrar("lint", &RegisterLint);

}  // namespace
}  // namespace gesture::cli
