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
  JointMotion motion;
  motion.joint_names = joint_names;
  motion.fps = fps;
  const double duration = time_s.back();
  const auto frames = static_cast<long>(std::floor(duration * fps + 1e-9)) + 1;
  for (long k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / fps;
    auto it = std::lower_bound(time_s.begin(), time_s.end(), t);
    size_t i = it == time_s.end() ? time_s.size() - 1 : static_cast<size_t>(it - time_s.begin());
    if (i > 0 && t - time_s[i - 1] < time_s[i] - t) --i;
    if (position[i].size() != joint_names.size() || velocity[i].size() != joint_names.size()) {
      std::string what = "sample ";
      what.append(std::to_string(i)).append(" has ").append(std::to_string(position[i].size()));
      what.append(" positions for ").append(std::to_string(joint_names.size())).append(" joints");
      throw Error("export.motion", what);
    }
    motion.time_s.push_back(t);
    motion.position.push_back(position[i]);
    motion.velocity.push_back(velocity[i]);
  }
  return motion;
}

}  // namespace gesture::interchange
