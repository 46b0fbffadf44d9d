#include "animation/kinematics.h"

#include <algorithm>
#include <functional>
#include <map>

#include "animation/urdf_tree.h"
#include "core/error.h"
#include "core/file_util.h"

namespace gesture::animation {

RobotKinematics ParseRobotKinematics(const std::string& urdf_xml, const std::string& source) {
  const urdf::ModelInterfaceSharedPtr model = ParseUrdfTree(urdf_xml, source);
  RobotKinematics k;
  k.name = model->getName();
  k.source = source;
  k.root_link = model->getRoot()->name;
  // Joints by parent link, sorted by name so the order does not depend on urdfdom's maps.
  std::map<std::string, std::vector<urdf::JointConstSharedPtr>> by_parent;
  for (const auto& [name, joint] : model->joints_) {
    if (joint) by_parent[joint->parent_link_name].push_back(joint);
  }
  for (auto& [link, joints] : by_parent) {
    std::sort(joints.begin(), joints.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
  }
  std::function<void(const std::string&, int)> visit = [&](const std::string& link, int parent_joint) {
    for (const auto& joint : by_parent[link]) {
      KinematicJoint j;
      j.name = joint->name;
      switch (joint->type) {
        case urdf::Joint::REVOLUTE: j.kind = KinematicJointKind::kRevolute; break;
        case urdf::Joint::CONTINUOUS: j.kind = KinematicJointKind::kContinuous; break;
        case urdf::Joint::PRISMATIC: j.kind = KinematicJointKind::kPrismatic; break;
        case urdf::Joint::FIXED: j.kind = KinematicJointKind::kFixed; break;
        default:
          throw Error("robot.urdf",
                      "joint type not supported by the exporters (revolute, continuous, prismatic, fixed)",
                      {.file = source, .field = "joint " + joint->name});
      }
      j.parent_link = joint->parent_link_name;
      j.child_link = joint->child_link_name;
      const auto& p = joint->parent_to_joint_origin_transform;
      j.origin_xyz = {p.position.x, p.position.y, p.position.z};
      p.rotation.getRPY(j.origin_rpy[0], j.origin_rpy[1], j.origin_rpy[2]);
      j.axis = {joint->axis.x, joint->axis.y, joint->axis.z};
      j.parent_joint = parent_joint;
      k.joints.push_back(j);
      visit(j.child_link, static_cast<int>(k.joints.size()) - 1);
    }
  };
  visit(k.root_link, -1);
  return k;
}

RobotKinematics LoadRobotKinematics(const std::string& urdf_path) {
  return ParseRobotKinematics(ReadFile(urdf_path), urdf_path);
}

}  // namespace gesture::animation
