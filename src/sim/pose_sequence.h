// A pose sequence: joint targets over time, the simplest motion a user can hand the simulator
// (docs/pose-sequence-format.md). Targets are linearly interpolated between keyframes; a joint a keyframe does
// not name keeps its previous target (home = 0 before its first mention).
//
//   PoseSequence seq = PoseSequence::Load("poses.json", model);
//   seq.TargetsAt(1.25, targets);   // one value per model.joints() entry
#pragma once

#include <string>
#include <vector>

#include "sim/sim.h"

namespace gesture::sim {

// The longest sequence `gesture play` renders, in seconds (keyframe times and duration_s; 10 minutes).
inline constexpr double kMaxPoseDurationS = 600.0;

struct PoseKeyframe {
  double time_s = 0.0;
  std::vector<double> targets;  // one per model joint, already filled from earlier keyframes
};

class PoseSequence {
 public:
  // Parses JSON text; `source` names the file in errors. Joint names are checked against the model and values
  // against the joint ranges; times and duration_s within [0, kMaxPoseDurationS]. Throws Error "pose.parse",
  // "pose.field", "pose.order", "pose.unknown_joint", "pose.range", "pose.duration".
  static PoseSequence Parse(const std::string& json_text, const std::string& source, const SimModel& model);
  static PoseSequence Load(const std::string& path, const SimModel& model);

  double duration_s() const { return duration_s_; }
  const std::vector<PoseKeyframe>& keyframes() const { return keyframes_; }
  void TargetsAt(double t, std::vector<double>& targets) const;

 private:
  std::vector<PoseKeyframe> keyframes_;
  double duration_s_ = 0.0;
};

}  // namespace gesture::sim
