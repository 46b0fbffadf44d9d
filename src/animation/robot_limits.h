// Joint limits of a robot, read from its URDF with urdfdom (the numbers animation clips are checked against).
//
// Usage:
//   gesture::animation::RobotLimits robot = gesture::animation::LoadRobotLimits("robots/haru/haru.urdf");
//   if (const JointLimit* j = robot.Find("neck_pitch")) use(j->lower, j->upper, j->velocity);
#pragma once

#include <string>
#include <vector>

namespace gesture::animation {

enum class JointKind { kRevolute, kContinuous, kPrismatic };

struct JointLimit {
  std::string name;
  JointKind kind = JointKind::kRevolute;
  double lower = 0.0;     // rad or m (continuous joints: -inf)
  double upper = 0.0;     // rad or m (continuous joints: +inf)
  double velocity = 0.0;  // rad/s or m/s, > 0
  double effort = 0.0;    // N*m or N
  const char* Unit() const { return kind == JointKind::kPrismatic ? "m" : "rad"; }
  const char* VelocityUnit() const { return kind == JointKind::kPrismatic ? "m/s" : "rad/s"; }
};

struct RobotLimits {
  std::string name;                // <robot name=...>
  std::string source;              // URDF path
  std::vector<JointLimit> joints;  // the movable joints, sorted by name

  const JointLimit* Find(const std::string& joint) const;
  // Clamps a position to the joint's [lower, upper].
  double Clamp(size_t joint_index, double value) const;
};

// Throws Error "robot.urdf" (unreadable/invalid URDF) or "robot.limits" (a movable joint without <limit> or with
// a non-positive velocity limit), naming the file and joint.
RobotLimits LoadRobotLimits(const std::string& urdf_path);
// Same from URDF text; `source` names it in errors.
RobotLimits ParseRobotLimits(const std::string& urdf_xml, const std::string& source);

}  // namespace gesture::animation
