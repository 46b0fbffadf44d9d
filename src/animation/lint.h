// gesture lint's GL-free checks: the robots' URDFs, and every animation library (index + clips) with the clips no
// index uses, against the robot's URDF limits. Each check returns sections (what it checked, a summary, the
// issues it found); the MuJoCo scene check of the same robots is sim::LintScenes (src/sim/scene_lint.h).
//
//   gesture::animation::LintParams params;  // the shipped robots/ and animations/
//   const gesture::animation::LintResult result = gesture::animation::LintAnimations(params);
//   result.IssueCount();  // 0: every library and clip is valid
#pragma once

#include <string>
#include <vector>

#include "core/error.h"

namespace gesture::animation {

struct LintSection {
  std::string what;           // "robot robots/haru/haru.urdf"
  std::string summary;        // "9 movable joints"
  std::vector<Error> issues;  // problems: lint fails
  std::vector<Error> notes;   // remarks that are not problems (lint still passes)
  // Accepted choices worth a second look, e.g. a clip remapped to another emotion or bin (lint still passes)
  std::vector<Error> warnings;
};

struct LintResult {
  std::vector<LintSection> sections;
  size_t IssueCount() const;
  size_t WarningCount() const;
};

struct LintParams {
  std::string robots_dir;      // one sub-folder per robot (<name>/<name>.urdf); "" = robots/ under the data root
  std::string urdf;            // the robot the animations are checked against; "" = <robots_dir>/haru/haru.urdf
  std::string animations_dir;  // every library index and clip in it; "" = animations/ under the data root
  std::string mapping;         // when set, only this library index (and its clips) instead of animations_dir

  std::string RobotsDir() const;
  std::string RobotUrdf() const;
  std::string AnimationsDir() const;
};

// One section per URDF (robot_urdf and every <robots_dir>/<name>/<name>.urdf): it loads with urdfdom and has limits
// on every movable joint.
LintResult LintRobots(const LintParams& params);

// One section per library index (LintLibrary: every problem of the index and its clips) and one for the clips
// that no index uses, all against RobotUrdf(). Without `mapping`, the .json files of animations_dir (not
// *.schema.json) are sorted into indexes and clips by content (IsLibraryIndex); a folder without an index is an
// issue "lint.no_library". Throws Error "lint.usage" (field animations_dir) when that folder does not exist.
LintResult LintAnimations(const LintParams& params);

}  // namespace gesture::animation
