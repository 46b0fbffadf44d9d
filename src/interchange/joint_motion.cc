#include "interchange/joint_motion.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gesture::interchange {

int JointMotion::JointIndex(const std::string& name) const {
  const auto it = std::find(joint_names.begin(), joint_names.end(), name);
  return it == joint_names.end() ? -1 : static_cast<int>(it - joint_names.begin());
}

JointMotion ResampleAtFps(const std::vector<std::string>& joint_names, const std::vector<double>& time_s,
                          const std::vector<std::vector<double>>& position,
                          const std::vector<std::vector<double>>& velocity, double fps) {
  if (!(fps > 0.0 && std::isfinite(fps))) throw Error("export.motion", "fps must be positive", {.field = "fps"});
  if (time_s.empty() || position.size() != time_s.size() || velocity.size() != time_s.size()) {
    throw Error("export.motion", "a recording needs one position and velocity row per sample time");
  }
  JointMotionResampler resampler(joint_names, fps);
  for (size_t i = 0; i < time_s.size(); ++i) resampler.Add(time_s[i], position[i], velocity[i]);
  return std::move(resampler).Finish();
}

JointMotionResampler::JointMotionResampler(std::vector<std::string> joint_names, double fps) {
  if (!(fps > 0.0 && std::isfinite(fps))) throw Error("export.motion", "fps must be positive", {.field = "fps"});
  motion_.joint_names = std::move(joint_names);
  motion_.fps = fps;
}

void JointMotionResampler::Take(const std::vector<double>& q, const std::vector<double>& v) {
  motion_.time_s.push_back(static_cast<double>(next_frame_) / motion_.fps);
  motion_.position.push_back(q);
  motion_.velocity.push_back(v);
  ++next_frame_;
}

void JointMotionResampler::Add(double t, const std::vector<double>& q, const std::vector<double>& v) {
  if (q.size() != motion_.joint_names.size() || v.size() != motion_.joint_names.size()) {
    std::string what = "sample ";
    what.append(std::to_string(samples_)).append(" has ").append(std::to_string(q.size()));
    what.append(" positions for ").append(std::to_string(motion_.joint_names.size())).append(" joints");
    throw Error("export.motion", what);
  }
  // Frame k takes the first sample at or after k / fps, or the one before it when that is strictly nearer.
  for (double frame_t = static_cast<double>(next_frame_) / motion_.fps; frame_t <= t;
       frame_t = static_cast<double>(next_frame_) / motion_.fps) {
    if (samples_ > 0 && frame_t - previous_t_ < t - frame_t) {
      Take(previous_q_, previous_v_);
    } else {
      Take(q, v);
    }
  }
  previous_t_ = t;
  previous_q_ = q;
  previous_v_ = v;
  ++samples_;
}

JointMotion JointMotionResampler::Finish() && {
  if (samples_ == 0) throw Error("export.motion", "a recording needs one position and velocity row per sample time");
  // Frames up to the last sample's time (within 1e-9 of a frame) take the last sample.
  const auto frames = static_cast<long>(std::floor(previous_t_ * motion_.fps + 1e-9)) + 1;
  while (next_frame_ < frames) Take(previous_q_, previous_v_);
  return std::move(motion_);
}

}  // namespace gesture::interchange
