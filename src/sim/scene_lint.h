// gesture lint's MuJoCo check of the robots (animation::LintRobots checks their URDFs): every
// <robots_dir>/<name>/scene.xml loads, holds its "home" keyframe for 0.5 s without a simulator warning, and has a
// position actuator over the same range as <name>.urdf for every movable joint of that URDF.
//
//   const gesture::animation::LintResult result = gesture::sim::LintScenes({.robots_dir = "robots"});
//   result.IssueCount();  // 0: every scene agrees with its URDF
#pragma once

#include <string>

#include "animation/lint.h"

namespace gesture::sim {

struct SceneLintParams {
  std::string robots_dir;         // one sub-folder per robot; "" = robots/ under the data root
  double range_tolerance = 1e-6;  // largest difference between an MJCF joint range and the URDF's limits (rad or m)
};

// One section per robot folder that has a scene.xml, in path order; issues "lint.mjcf_joint" (a URDF joint the
// MJCF lacks), "lint.mjcf_actuator" (no position actuator drives it), "lint.mjcf_range" (the ranges differ), each
// naming the scene and "joint <name>", or the error that stopped loading or stepping the scene.
animation::LintResult LintScenes(const SceneLintParams& params);

}  // namespace gesture::sim
