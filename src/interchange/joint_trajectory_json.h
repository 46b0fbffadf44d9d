// trajectory.json: the robot's joint motion in the field layout of ROS 2 trajectory_msgs/msg/JointTrajectory, so a
// ROS node can publish it to a real robot's joint trajectory controller (docs/exports.md):
//   {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
//    "joint_names": [...],
//    "points": [{"positions": [...], "velocities": [...], "accelerations": [], "effort": [],
//                "time_from_start": {"sec": S, "nanosec": N}}, ...]}
#pragma once

#include <nlohmann/json.hpp>

#include "interchange/joint_motion.h"

namespace gesture::interchange {

nlohmann::ordered_json MotionToJointTrajectory(const JointMotion& motion);

}  // namespace gesture::interchange
