#include "sim/scene_lint.h"

#include <cmath>
#include <filesystem>
#include <set>

#include "animation/robot_limits.h"
#include "core/paths.h"
#include "sim/sim.h"

namespace gesture::sim {
namespace {

namespace fs = std::filesystem;

// The scene's joint for every movable joint of the URDF: present, actuated, over the same range.
void CompareWithUrdf(const SimModel& model, const std::string& scene, const std::string& urdf, double tolerance,
                     std::vector<Error>& issues) {
  for (const auto& limit : animation::LoadRobotLimits(urdf).joints) {
    const Location where{.file = scene, .field = "joint " + limit.name};
    int index = -1;
    try {
      index = model.JointIndex(limit.name);
    } catch (const Error& e) {
      issues.emplace_back("lint.mjcf_joint", "URDF joint missing from the MJCF: " + e.message(), where);
      continue;
    }
    const Joint& joint = model.joints()[static_cast<size_t>(index)];
    if (joint.actuator_id < 0)
      issues.emplace_back("lint.mjcf_actuator", "no position actuator drives this joint", where);
    if (std::abs(joint.lower - limit.lower) > tolerance || std::abs(joint.upper - limit.upper) > tolerance)
      issues.emplace_back("lint.mjcf_range",
                          "MJCF range [" + std::to_string(joint.lower) + ", " + std::to_string(joint.upper) +
                              "] differs from the URDF's [" + std::to_string(limit.lower) + ", " +
                              std::to_string(limit.upper) + "]",
                          where);
  }
}

}  // namespace

animation::LintResult LintScenes(const SceneLintParams& params) {
  animation::LintResult out;
  const std::string robots_dir = params.robots_dir.empty() ? DataPath("robots") : params.robots_dir;
  if (!fs::is_directory(robots_dir)) return out;
  std::set<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(robots_dir)) {
    if (entry.is_directory() && fs::exists(entry.path() / "scene.xml")) folders.insert(entry.path());
  }
  for (const fs::path& folder : folders) {
    const std::string scene = (folder / "scene.xml").string();
    animation::LintSection s{"scene " + scene, "", {}};
    try {
      const SimModel model = SimModel::Load(scene);
      SimState state(model);
      state.ResetToKeyframe("home");
      state.StepFor(0.5);
      state.ThrowIfWarnings();
      const fs::path urdf = RobotUrdfPath(folder.string());
      if (fs::exists(urdf)) CompareWithUrdf(model, scene, urdf.string(), params.range_tolerance, s.issues);
      s.summary = std::to_string(model.joints().size()) + " joints, 0.5 s at home without warnings";
    } catch (const Error& e) {
      s.issues.push_back(e);
    }
    out.sections.push_back(std::move(s));
  }
  return out;
}

}  // namespace gesture::sim
