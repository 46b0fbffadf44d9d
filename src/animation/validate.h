// Checks a clip against a robot's joint limits and the scheduler's assumptions (docs/animation-format.md,
// "Validation"). Every problem becomes a gesture::Error with a stable id, naming file, clip, track and value:
//   [gesture.clip.position_limit] animations/joy_high.json: clip 'joy_high' track 'neck_pitch' key 3:
//   value 0.9 exceeds upper limit 0.6 rad
//
// Usage:
//   std::vector<gesture::Error> issues = gesture::animation::ValidateClip(clip, robot);
//   gesture::animation::RequireValid(clip, robot);  // throws the first issue
#pragma once

#include <vector>

#include "animation/clip.h"
#include "animation/robot_limits.h"
#include "core/error.h"

namespace gesture::animation {

struct ValidationParams {
  int samples_per_segment = 256;     // the interpolated curve is checked at this many points per key interval
  double stroke_tolerance_s = 0.02;  // stroke sync point vs peak displacement of the stroke joint
  double home_tolerance = 1e-9;      // first/last value of a one-shot clip must be the home pose (0)
};

// All issues of the clip, in track order (empty when valid). Ids: clip.unknown_joint, clip.position_limit,
// clip.velocity_limit, clip.stroke_mismatch, clip.not_home, clip.loop_seam. A clip with "amplitude" is checked as
// written and, where that passes, at its largest scale (Clip::MaxAmplitudeScale, when > 1): those position and
// velocity issues have fields ending " at amplitude.at_bin_max" and show "scaled (written x scale)".
std::vector<Error> ValidateClip(const Clip& clip, const RobotLimits& robot, const ValidationParams& params = {});

// Throws the first issue of ValidateClip.
void RequireValid(const Clip& clip, const RobotLimits& robot, const ValidationParams& params = {});

// Time (s) of the largest |value| of a track's curve (first one on ties), sampled as ValidateClip does.
double PeakDisplacementTime(const Track& track, int samples_per_segment = 256);

}  // namespace gesture::animation
