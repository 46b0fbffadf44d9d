#include "animation/robot_limits.h"


#include <algorithm>
#include <cmath>
#include <limits>

#include "animation/urdf_tree.h"
#include "core/error.h"
#include "core/file_util.h"

namespace gesture::animation {

const JointLimit* RobotLimits::Find(const std::string& joint) const {
  for (const JointLimit& j : joints)
    if (j.name == joint) return &j;
  return nullptr;
}

double RobotLimits::Clamp(size_t joint_index, double value) const {
  const JointLimit& j = joints[joint_index];
  return std::clamp(value, j.lower, j.upper);
}

RobotLimits ParseRobotLimits(const std::string& urdf_xml, const std::string& source) {
  const urdf::ModelInterfaceSharedPtr model = ParseUrdfTree(urdf_xml, source);
  RobotLimits robot;
  robot.name = model->getName();
  robot.source = source;
  for (const auto& [name, joint] : model->joints_) {
    if (!joint) continue;
    JointLimit limit;
    limit.name = name;
    switch (joint->type) {
      case urdf::Joint::REVOLUTE: limit.kind = JointKind::kRevolute; break;
      case urdf::Joint::CONTINUOUS: limit.kind = JointKind::kContinuous; break;
      case urdf::Joint::PRISMATIC: limit.kind = JointKind::kPrismatic; break;
      default: continue;  // fixed, floating, planar: not animated
    }
    if (!joint->limits)
      throw Error("robot.limits", "movable joint has no <limit> element",
                  {.file = source, .field = "joint '" + name + "'"});
    limit.lower = joint->limits->lower;
    limit.upper = joint->limits->upper;
    limit.velocity = joint->limits->velocity;
    limit.effort = joint->limits->effort;
    if (limit.kind == JointKind::kContinuous) {
      limit.lower = -std::numeric_limits<double>::infinity();
      limit.upper = std::numeric_limits<double>::infinity();
    } else if (!(limit.lower < limit.upper)) {
      throw Error("robot.limits", "lower limit must be below upper limit",
                  {.file = source, .field = "joint '" + name + "'"});
    }
    if (!(limit.velocity > 0.0))
      throw Error("robot.limits", "velocity limit must be > 0", {.file = source, .field = "joint '" + name + "'"});
    robot.joints.push_back(limit);
  }
  std::sort(robot.joints.begin(), robot.joints.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  if (robot.joints.empty()) throw Error("robot.limits", "the URDF has no movable joints", {.file = source});
  return robot;
}

RobotLimits LoadRobotLimits(const std::string& urdf_path) { return ParseRobotLimits(ReadFile(urdf_path), urdf_path); }

}  // namespace gesture::animation
