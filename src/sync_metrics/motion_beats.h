// Motion beats: the moments a movement pauses or turns, found as local minima of joint speed in a trajectory
// sampled at a fixed rate. Two detectors, one per reference metric (docs/timing-checks.md, "Synchrony metrics"):
//   PerJointMotionBeats   BEAT/EMAGE: each joint alone; its speed divided by its mean speed; a frame is a beat
//                         when its speed is strictly below every speed within `order` frames on both sides and
//                         the normalized speed passes `speed_threshold` (see ThresholdAt)
//   EnvelopeMotionBeats   AIST++: the sum of all joints' frame-to-frame displacements; strict local minima
//                         within `order` frames, no threshold
//
//   gesture::sync::MotionSeries m = gesture::sync::ResampleAtFps(names, times_s, positions, 30.0);
//   std::vector<std::vector<double>> beats_s = gesture::sync::PerJointMotionBeats(m);   // per joint, seconds
//   std::vector<double> kinetic_s = gesture::sync::EnvelopeMotionBeats(ResampleAtFps(..., 60.0));
//
// Minima follow scipy.signal.argrelextrema(v, np.less, order) with its default mode "clip": neighbours beyond
// the ends are the end sample itself, so the first and last frames are never beats. Pure and deterministic.
#pragma once

#include <string>
#include <vector>

namespace gesture::sync {

// Joint positions at a fixed rate: frame k is at time k / fps.
struct MotionSeries {
  double fps = 0.0;
  std::vector<std::string> names;           // one per channel (joint)
  std::vector<std::vector<double>> frames;  // [frame][channel]
  double FrameTime(int frame) const { return frame / fps; }
};

// Linear interpolation of a trajectory sampled at increasing times (e.g. every physics step) at k / fps for
// k = 0 .. floor(last_time * fps) (times before the first sample take the first sample). Throws Error
// "sync.input" for an empty trajectory, times that decrease, or a row whose size is not names.size(), and
// "sync.params" for fps <= 0.
MotionSeries ResampleAtFps(const std::vector<std::string>& names, const std::vector<double>& times_s,
                           const std::vector<std::vector<double>>& positions, double fps);

// The channels whose range of motion (max - min over the series) is at least min_range, in their order.
MotionSeries MovingChannels(const MotionSeries& series, double min_range);

// Where the speed threshold is tested. EMAGE's code states it at the minimum itself (a pause of a joint that
// still moves faster than 0.3 of its mean speed). A 1-dof joint that reverses passes through speed 0, so that
// rule removes every reversal of a robot joint; kWindow keeps a minimum when the joint moves faster than the
// threshold somewhere within `order` frames of it (a pause inside motion, not a rest).
enum class ThresholdAt { kMinimum, kWindow };

struct PerJointBeatParams {
  int order = 7;                 // frames each side (EMAGE: 7 at 30 fps, 233 ms)
  double speed_threshold = 0.3;  // normalized speed (speed / the joint's mean speed) to exceed (EMAGE: 0.3)
  ThresholdAt threshold_at = ThresholdAt::kWindow;
};

// Speed per joint: central differences inside, one-sided at the ends, in units per second. [frame][channel]
std::vector<std::vector<double>> JointSpeeds(const MotionSeries& series);

// One list of beat times (seconds, increasing) per channel of `series`; a channel that never moves has none.
// Throws Error "sync.params" for order < 1 or fps <= 0.
std::vector<std::vector<double>> PerJointMotionBeats(const MotionSeries& series, const PerJointBeatParams& params = {});

struct EnvelopeBeatParams {
  int order = 10;  // frames each side (AIST++: 10 at 60 fps, 167 ms)
};

// The kinetic envelope: sum over channels of |position[k] - position[k-1]|; 0 at frame 0.
std::vector<double> KineticEnvelope(const MotionSeries& series);

// Beat times (seconds, increasing) of the kinetic envelope. Throws Error "sync.params" for order < 1 or fps <= 0.
std::vector<double> EnvelopeMotionBeats(const MotionSeries& series, const EnvelopeBeatParams& params = {});

// Indices n with v[n] < v[clip(n +- k)] for k = 1..order (argrelextrema(v, np.less, order), mode "clip").
std::vector<int> StrictLocalMinima(const std::vector<double>& v, int order);

}  // namespace gesture::sync
