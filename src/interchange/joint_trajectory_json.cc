#include "interchange/joint_trajectory_json.h"

#include <cmath>

namespace gesture::interchange {

nlohmann::ordered_json MotionToJointTrajectory(const JointMotion& motion) {
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (size_t f = 0; f < motion.time_s.size(); ++f) {
    // builtin_interfaces/Duration: whole seconds plus nanoseconds in [0, 1e9).
    const auto total_ns = static_cast<long long>(std::llround(motion.time_s[f] * 1e9));
    nlohmann::ordered_json point;
    point["positions"] = motion.position[f];
    point["velocities"] = motion.velocity[f];
    point["accelerations"] = nlohmann::ordered_json::array();
    point["effort"] = nlohmann::ordered_json::array();
    point["time_from_start"] = {{"sec", total_ns / 1000000000LL}, {"nanosec", total_ns % 1000000000LL}};
    points.push_back(std::move(point));
  }
  nlohmann::ordered_json doc;
  doc["header"] = {{"stamp", {{"sec", 0}, {"nanosec", 0}}}, {"frame_id", ""}};
  doc["joint_names"] = motion.joint_names;
  doc["points"] = std::move(points);
  return doc;
}

}  // namespace gesture::interchange
