// Module interchange: the robot's joint motion for other tools: BVH writer and parser, ROS 2 JointTrajectory JSON.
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

// ResampleAtFps fed one sample at a time, so a recording need not be kept to be exported: keeps only the
// previous sample and the frames taken so far (docs/rendering.md, "Memory"). Same result as ResampleAtFps.
//   JointMotionResampler r(names, 30.0);
//   for (each recorded sample) r.Add(t, q, v);
//   JointMotion motion = std::move(r).Finish();
class JointMotionResampler {
 public:
  // Throws Error "export.motion" for a non-positive fps.
  JointMotionResampler(std::vector<std::string> joint_names, double fps);
  // Sample times must increase. Throws Error "export.motion" when q or v does not hold one value per joint.
  void Add(double t, const std::vector<double>& q, const std::vector<double>& v);
  // Throws Error "export.motion" when no sample was added.
  JointMotion Finish() &&;

 private:
  void Take(const std::vector<double>& q, const std::vector<double>& v);
  JointMotion motion_;
  long next_frame_ = 0;
  long samples_ = 0;
  double previous_t_ = 0.0;
  std::vector<double> previous_q_, previous_v_;
};

}  // namespace gesture::interchange
