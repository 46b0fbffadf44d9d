// The robot's kinematic tree from its URDF (urdfdom): every joint with its parent and child link, origin and
// axis, in tree order (a joint comes after the joint that moves its parent link). Exporters (BVH) need it;
// clip validation only needs the limits (robot_limits.h).
//
//   gesture::animation::RobotKinematics k = gesture::animation::LoadRobotKinematics("robots/haru/haru.urdf");
//   for (const auto& j : k.joints) ...  // j.parent_joint is the index of the joint that moves j's parent link
#pragma once

#include <array>
#include <string>
#include <vector>

namespace gesture::animation {

enum class KinematicJointKind { kRevolute, kContinuous, kPrismatic, kFixed };

struct KinematicJoint {
  std::string name;
  KinematicJointKind kind = KinematicJointKind::kFixed;
  std::string parent_link, child_link;
  std::array<double, 3> origin_xyz{};   // m, in the parent link's frame
  std::array<double, 3> origin_rpy{};   // rad, URDF fixed-axis roll-pitch-yaw
  std::array<double, 3> axis{1, 0, 0};  // unit vector in the joint frame
  int parent_joint = -1;                // index into RobotKinematics::joints; -1 = attached to the root link
};

struct RobotKinematics {
  std::string name;
  std::string source;
  std::string root_link;
  std::vector<KinematicJoint> joints;  // tree order: depth first from the root, children by joint name
};

// Throws Error "robot.urdf" (unreadable or invalid URDF, naming the file).
RobotKinematics LoadRobotKinematics(const std::string& urdf_path);
RobotKinematics ParseRobotKinematics(const std::string& urdf_xml, const std::string& source);

}  // namespace gesture::animation
