// A URDF parsed by urdfdom and checked to be one tree, for the readers of robot_limits.h and kinematics.h.
//
//   urdf::ModelInterfaceSharedPtr model = ParseUrdfTree(ReadFile("robots/haru/haru.urdf"), "haru.urdf");
//
// urdfdom accepts joints that form a loop away from the root (a joint whose parent is one of its own descendants):
// those links hang off no root, so the kinematic walk never reaches them, and their child links keep each other
// alive (shared_ptr to shared_ptr) after the model is dropped. Such a file is refused here, and the loop is cut so
// that nothing leaks.
#pragma once

#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include <string>

namespace gesture::animation {

// Throws Error "robot.urdf" naming `source` when urdfdom rejects the text or a link is not reachable from the root.
urdf::ModelInterfaceSharedPtr ParseUrdfTree(const std::string& urdf_xml, const std::string& source);

}  // namespace gesture::animation
