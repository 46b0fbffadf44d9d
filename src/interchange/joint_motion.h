// Joint-space motion sampled at a fixed rate: what the exporters write (BVH, ROS JointTrajectory JSON).
#pragma once

#include <string>
#include <vector>

namespace gesture::interchange {

struct JointMotion {
  std::vector<std::string> joint_names;
  double fps = 30.0;
  std::vector<double> time_s;                 // one per frame, from 0
  std::vector<std::vector<double>> position;  // [frame][joint], rad or m
  std::vector<std::vector<double>> velocity;  // [frame][joint], rad/s or m/s

  int JointIndex(const std::string& name) const;  // -1 when absent
};

// Frame k of `fps` takes the recorded sample nearest to k / fps. `time_s` is the recording's sample times
// (increasing); position/velocity are [sample][joint]. Throws Error "export.motion" on inconsistent sizes.
JointMotion ResampleAtFps(const std::vector<std::string>& joint_names, const std::vector<double>& time_s,
                          const std::vector<std::vector<double>>& position,
                          const std::vector<std::vector<double>>& velocity, double fps);

}  // namespace gesture::interchange
