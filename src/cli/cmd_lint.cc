// gesture lint: validates the robot description and every animation library (index + clips) against the robot's
// URDF limits; prints a summary and exits non-zero with the list of issues when anything is wrong (warnings and
// notes are printed and pass). The checks are animation::LintRobots and LintAnimations (src/animation/lint.h)
// and, when sim is built (GESTURE_HAVE_SIM), sim::LintScenes (src/sim/scene_lint.h); this file runs them in
// order and prints their sections.
#include <functional>
#include <iostream>

#include "animation/lint.h"
#include "cli/command.h"
#include "cli/usage_error.h"
#include "core/error.h"

#ifdef GESTURE_HAVE_SIM
#include "sim/scene_lint.h"
#endif

namespace gesture::cli {
namespace {

using LintCheck = std::function<animation::LintResult(const animation::LintParams&)>;

const std::vector<LintCheck> kLintChecks = {
    &animation::LintRobots,
#ifdef GESTURE_HAVE_SIM
    [](const animation::LintParams& p) { return sim::LintScenes({.robots_dir = p.robots_dir}); },
#endif
    &animation::LintAnimations,
};

void PrintSection(const animation::LintSection& section) {
  std::cout << (section.issues.empty() ? "ok    " : "FAIL  ") << section.what;
  if (!section.summary.empty()) std::cout << ": " << section.summary;
  if (!section.issues.empty()) std::cout << " (" << section.issues.size() << " issues)";
  if (!section.warnings.empty()) std::cout << " (" << section.warnings.size() << " warnings)";
  std::cout << "\n";
  for (const auto& issue : section.issues) std::cout << "  " << issue.what() << "\n";
  for (const auto& warning : section.warnings) std::cout << "  warning: " << warning.what() << "\n";
  for (const auto& note : section.notes) std::cout << "  note: " << note.what() << "\n";
}

void RunLint(const animation::LintParams& params) {
  size_t issue_count = 0, warning_count = 0;
  for (const LintCheck& check : kLintChecks) {
    const animation::LintResult result = check(params);  // printed before the next check runs
    for (const auto& section : result.sections) PrintSection(section);
    issue_count += result.IssueCount();
    warning_count += result.WarningCount();
  }
  if (issue_count > 0) throw Error("lint.failed", std::to_string(issue_count) + " issue(s); see the list above");
  std::cout << "lint: no issues"
            << (warning_count > 0 ? ", " + std::to_string(warning_count) + " warning(s) above" : std::string()) << "\n";
}

void AddLintOptions(CLI::App& command, animation::LintParams& params) {
  command.description(
      "Validate the robots (URDF limits; each scene.xml loads in MuJoCo, holds its home keyframe without "
      "warnings, and has an actuator over the URDF range for every joint) and the animation libraries "
      "(index + every clip) against the URDF joint limits; prints a summary, exits 1 listing every issue "
      "when something is wrong.");
  RequireExistingFolder(command.add_option("--robots", params.robots_dir,
                                           "Folder of robots (<name>/<name>.urdf); default <root>/robots"));
  RequireExistingFile(command.add_option("--urdf", params.urdf,
                                         "URDF the animations are checked against (default <robots>/haru/haru.urdf)"));
  auto* animations =
      command.add_option("--animations", params.animations_dir,
                         "Folder whose library indexes and clips are checked; default <root>/animations");
  auto* mapping =
      RequireExistingFile(command.add_option("--mapping", params.mapping, "Check only this library index file"));
  animations->excludes(mapping);
  mapping->excludes(animations);
}

const Registrar kRegistrar("lint", "validate the robots and the animation libraries against the robots' URDF limits",
                           &AddLintOptions, &RunLint);

}  // namespace
}  // namespace gesture::cli
