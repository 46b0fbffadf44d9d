// BVH (Biovision hierarchy) export of the robot's joint motion, for Blender's BVH importer, the GENEA
// visualizer and other animation tools; format and conventions: docs/exports.md.
//
//   auto kinematics = gesture::animation::LoadRobotKinematics("robots/haru/haru.urdf");
//   gesture::WriteFileAtomic("trajectory.bvh", gesture::interchange::MotionToBvh(kinematics, motion));
//
// Hierarchy: ROOT is the URDF root link (6 channels, all zero: the robot stands still); every movable URDF joint
// is a JOINT named after it, under the nearest movable ancestor; fixed joints are folded into offsets and rest
// rotations. Revolute and continuous joints have "Zrotation Xrotation Yrotation" (degrees, R = Rz Rx Ry);
// prismatic joints add "Xposition Yposition Zposition" first, written as OFFSET + displacement (the
// convention of Blender's importer). Lengths in centimetres, Z up as in the URDF. Leaves end in an End Site.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "animation/kinematics.h"
#include "interchange/joint_motion.h"

namespace gesture::interchange {

// Joints of the kinematics that `motion` does not hold stay at 0. Throws Error "export.bvh" for a motion joint
// the kinematics lack.
std::string MotionToBvh(const animation::RobotKinematics& kinematics, const JointMotion& motion);

// A parsed BVH file (any BVH with ROOT/JOINT/End Site and a MOTION section).
struct BvhNode {
  std::string name;
  int parent = -1;  // index into BvhDocument::nodes
  bool end_site = false;
  std::array<double, 3> offset{};
  std::vector<std::string> channels;  // e.g. "Xposition", "Zrotation"
  int first_channel = 0;              // column of channels[0] in a frame
};
struct BvhDocument {
  std::vector<BvhNode> nodes;  // in file order
  double frame_time_s = 0.0;
  std::vector<std::vector<double>> frames;  // [frame][channel column]
  int channel_count = 0;
  int NodeIndex(const std::string& name) const;  // -1 when absent
};
// Throws Error "bvh.parse" naming the source, the line and what was expected.
BvhDocument ParseBvh(const std::string& text, const std::string& source);

// The inverse of MotionToBvh: joint positions per frame recovered from a BVH written for these kinematics.
JointMotion JointMotionFromBvh(const animation::RobotKinematics& kinematics, const BvhDocument& bvh);

}  // namespace gesture::interchange
