// The beat layer: which of the speech's beat events get a beat, and the curve that moves the robot through them
// (docs/scheduling.md, "Beat layer"). Layers, bottom first: idle, beats, iconic gestures. A beat never moves the
// robot inside an iconic gesture's window or its stroke search window, so it can never be the peak the timing
// check measures.
//
//   BeatLayer layer = BuildBeatLayer(*library.BeatStyleFor(emotion), events, gestures, audio_end_ms, joint_names,
//                                    {.lag_ms = 35});
//   double q = layer.Offset(joint, t_ms);   // added to the joint's target
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "animation/beat_style.h"
#include "animation/robot_limits.h"
#include "core/types.h"
#include "schedule/span_index.h"

namespace gesture::schedule {

struct ScheduledGesture;

struct BeatLayerParams {
  // How much later than commanded the robot's motion turns (actuator lag of the beat motion, measured by
  // check::MeasureBeatLag): each beat is commanded this much before its event.
  double lag_ms = 0.0;
  // With `robot`: the iconic gestures' commanded targets at t_ms, added into q (one entry per timeline joint). A
  // beat whose move, added to them, would drive a joint faster than velocity_fraction x its velocity limit (a beat
  // riding on a gesture's preparation or retraction) is dropped (BeatLayer::too_fast).
  const animation::RobotLimits* robot = nullptr;
  std::function<void(double t_ms, std::vector<double>& q)> gesture_targets;
  double velocity_fraction = 1.0;
};

struct ScheduledBeat {
  double time_ms = 0.0;       // the event: where the robot's motion should turn
  double commanded_ms = 0.0;  // time_ms - lag_ms: the curve's key
  double strength = 0.0;      // the event's, 0..1
  double weight = 0.0;        // the key's weight: x each style joint's amplitude
  std::string source;         // the event's ("onset", "stress", "word")
  int word_index = -1;
};

class BeatLayer {
 public:
  const std::vector<ScheduledBeat>& beats() const { return beats_; }  // by time
  int suppressed() const { return suppressed_; }  // events strong enough but inside an iconic gesture's window
  int too_fast() const { return too_fast_; }      // beats dropped for a joint's velocity limit
  const animation::BeatCurve& curve() const { return curve_; }
  // The style's joints as indices into the timeline's joint names, and their amplitudes.
  const std::vector<int>& joints() const { return joints_; }
  const std::vector<double>& amplitudes() const { return amplitudes_; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  // The joint that moves most (largest |amplitude|; the first such): what a beat's "joint" and "amplitude" name
  // (timeline.json, timing.json).
  size_t primary() const;
  const std::string& primary_joint() const { return joint_names_[primary()]; }
  double PrimaryValue(const ScheduledBeat& beat) const { return beat.weight * amplitudes_[primary()]; }
  double lag_ms() const { return lag_ms_; }
  bool empty() const { return beats_.empty(); }
  // 0..1: how much the layer holds the robot at t_ms, rising over blend_ms from each run's first key and falling
  // over blend_ms to its last; the idle layer is crossfaded out under it as under a gesture. O(log n) for n runs.
  double Envelope(double t_ms, double blend_ms) const;
  // Adds the layer's targets at t_ms to q (one entry per timeline joint).
  void AddTo(double t_ms, std::vector<double>& q) const;

 private:
  friend BeatLayer BuildBeatLayer(const animation::BeatStyle&, const std::vector<BeatEvent>&,
                                  const std::vector<ScheduledGesture>&, double, const std::vector<std::string>&,
                                  const BeatLayerParams&);
  std::vector<ScheduledBeat> beats_;
  int suppressed_ = 0;
  int too_fast_ = 0;
  animation::BeatCurve curve_;
  SpanIndex run_spans_;  // curve_'s runs, for Envelope
  std::vector<int> joints_;
  std::vector<double> amplitudes_;
  std::vector<std::string> joint_names_;
  double lag_ms_ = 0.0;
};

// Chooses beats: events at least style.min_strength strong, strongest first, no two closer than
// style.min_spacing_ms, each with its motion ([commanded - settle, time + settle]) inside the audio and outside
// every gesture's window [min(entry, planned stroke - 250 ms), max(end, planned stroke + 300 ms)]. A gesture's
// window also ends a run of beats. `joint_names` are the timeline's; a style joint not among them is skipped.
BeatLayer BuildBeatLayer(const animation::BeatStyle& style, const std::vector<BeatEvent>& events,
                         const std::vector<ScheduledGesture>& gestures, double audio_end_ms,
                         const std::vector<std::string>& joint_names, const BeatLayerParams& params = {});

}  // namespace gesture::schedule
