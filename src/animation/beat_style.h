// Beat styles: how an emotion moves the robot on the rhythm of its speech (library.json's "beats" section,
// docs/animation-format.md "Beat styles"), and the beat curve that realizes a list of beats.
//
// A beat is a short head/neck/eye motion whose turning point lands on a beat event of the speech. The layer is
// one curve of weights through keys: home (0) before a run of beats, then one key per beat (the down beat
// +scale, the next one rebound x scale, alternating), home again after the run. Every joint of the style moves
// as weight x its amplitude. Between keys the weight follows a minimum-jerk (quintic) profile, so the motion
// turns, and its speed is 0, exactly at each key: the motion beat a viewer (and BeatAlign) sees is the key.
//
//   const BeatStyle* style = library.BeatStyleFor(gesture::Emotion::kAnger);   // nullptr: no beats
//   BeatCurve curve = BuildBeatCurve(*style, {{.time_ms = 400, .strength = 0.8}, {.time_ms = 750}});
//   double w = curve.WeightAt(520.0);   // joint j's target adds w * style->joints[j].amplitude
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "animation/robot_limits.h"
#include "core/error.h"

namespace gesture::animation {

struct BeatJoint {
  std::string joint;
  double amplitude = 0.0;  // rad or m at a down beat of strength 1 (the sign sets the direction)
};

struct BeatStyle {
  std::vector<BeatJoint> joints;  // at least one
  double min_spacing_ms = 350.0;  // no two beats closer than this (the style's top rate)
  double min_strength = 0.3;      // beat events weaker than this (0..1) get no beat
  double rebound = -0.5;          // the alternate beats' weight, as a share of a down beat (-1..1)
  double min_scale = 0.6;         // a beat of strength 0 moves min_scale x amplitude, strength 1 the full amplitude
  double settle_ms = 300.0;       // from home into a run's first beat, and from its last beat back home
  double max_gap_ms = 900.0;      // beats further apart than this return home in between (a new run)
  // Peak speed of one beat-to-beat move of `delta` (weight x amplitude) over `duration_ms`: the quintic's 1.875.
  static double PeakSpeed(double delta, double duration_ms) { return 1.875 * std::abs(delta) / (duration_ms / 1000.0); }
};

// The issues of a style against the robot (library.beats): unknown or fixed joints, amplitudes beyond a joint's
// range, parameters out of range, and moves at min_spacing_ms or settle_ms faster than velocity_fraction x a
// joint's velocity limit. `field` prefixes the fields named ("beats.anger").
std::vector<Error> ValidateBeatStyle(const BeatStyle& style, const RobotLimits& robot, const std::string& file,
                                     const std::string& field, double velocity_fraction = 0.5);

// One beat of the layer: where the motion turns (time_ms, commanded) and how strongly.
struct BeatKey {
  double time_ms = 0.0;
  double weight = 0.0;  // x each joint's amplitude; 0 = home
};

struct BeatInstant {
  double time_ms = 0.0;
  double strength = 1.0;  // 0..1
  bool new_run = false;   // starts a run (from home) even when close to the previous beat
};

// The layer's weight over time: keys in time order, quintic in between, 0 outside.
class BeatCurve {
 public:
  struct Run {
    double from_ms = 0.0;  // its first key (home)
    double to_ms = 0.0;    // its last key (home)
  };
  BeatCurve() = default;
  // A curve through given keys, with no beats or runs recorded (BuildBeatCurve records them).
  explicit BeatCurve(std::vector<BeatKey> keys) : keys_(std::move(keys)) {}
  double WeightAt(double time_ms) const;
  const std::vector<BeatKey>& keys() const { return keys_; }
  // keys()[beat_keys()[i]] is the key of beats[i] passed to BuildBeatCurve.
  const std::vector<size_t>& beat_keys() const { return beat_keys_; }
  const std::vector<Run>& runs() const { return runs_; }  // in time order

 private:
  friend BeatCurve BuildBeatCurve(const BeatStyle& style, const std::vector<BeatInstant>& beats);
  std::vector<BeatKey> keys_;
  std::vector<size_t> beat_keys_;
  std::vector<Run> runs_;
};

// The weight of the beat at `index` of a run (0 = its first): min_scale..1 by strength, alternate ones x rebound.
double BeatWeight(const BeatStyle& style, int index_in_run, double strength);

// Keys for beats in time order (their commanded times): a run starts settle_ms before its first beat at home and
// ends settle_ms after its last one at home; beats more than max_gap_ms apart, or marked new_run, start a new run.
BeatCurve BuildBeatCurve(const BeatStyle& style, const std::vector<BeatInstant>& beats);

}  // namespace gesture::animation
