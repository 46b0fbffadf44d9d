// Module check: when strokes really happen (simulation, pixel witness), the delivered video read back; lag calibration.
// When does a gesture's stroke really happen? Two independent measurements of the played motion, one rule:
//  - from the simulation: the stroke joint's displacement from the rest pose, in the direction of the clip's
//    stroke (a nod down peaks at its lowest point, whatever the wind-up before it);
//  - from the rendered frames: the same displacement as the pixels show it (check/pixel_pose.h: estimated from
//    segmentation images, never from the simulation state).
// The stroke is when the displacement arrives at its extreme: the first moment, on the rise to its largest value
// in the window, that it comes within StrokeWindow::top_share of that value (linear between samples). For a
// nod that is a little before its turning point; for a stroke that holds its pose it is the arrival, where the
// bare maximum would fall anywhere on the hold (the actuator creeps by 1e-5 rad there, and the pixels not at all).
// The bands a measured stroke is judged by are report/bands.h.
#pragma once

#include <cmath>
#include <span>
#include <string_view>
#include <vector>

#include "sim/sim.h"

namespace gesture::check {

// Search window and reference for one gesture, in seconds of playback time.
struct StrokeWindow {
  double reference_s = 0.0;  // when the robot showed the rest pose the displacement is measured from
  double begin_s = 0.0;      // search the peak in [begin_s, end_s]
  double end_s = 0.0;
  int direction = 0;       // +1: the stroke is a maximum of the joint, -1: a minimum, 0: either (|displacement|)
  double top_share = 0.1;  // the stroke is the arrival within this share of the peak displacement; 0: the peak
};

// A displacement from rest as the stroke's direction counts it: direction * d, |d| for direction 0.
inline double InStrokeDirection(double displacement, int direction) {
  return direction == 0 ? std::abs(displacement) : direction * displacement;
}

// The stroke instant of a displacement signal (value[i] at times[i], increasing times, already in the stroke's
// direction and measured from rest): the arrival rule above. Samples outside the window are only used to
// interpolate the arrival at the window's start. Throws Error "check.window" when the window holds no samples.
// Reads only the samples of StrokeSamples(times, window), found by bisection: O(log n + window), so that measuring
// every gesture of a long utterance stays linear in its length.
double StrokeInstant(const std::vector<double>& times, const std::vector<double>& value, const StrokeWindow& window);
// The same on the samples StrokeSamples names (times and value cut to them), for a caller that computes the
// values of those samples only.
double StrokeInstant(std::span<const double> times, std::span<const double> value, const StrokeWindow& window);

// [begin, end) of the samples StrokeInstant reads in increasing `times`: those in the window and the one before it.
struct SampleRange {
  size_t begin = 0;
  size_t end = 0;
};
SampleRange StrokeSamples(const std::vector<double>& times, const StrokeWindow& window);
// [begin, end) of the samples inside the window (within 1e-9 s of its ends), in increasing `times`.
SampleRange WindowSamples(const std::vector<double>& times, const StrokeWindow& window);

// The stroke instant of direction * (q(t) - q(reference)) (|q - q(reference)| for direction 0) of one joint column
// of the trajectory. Throws Error "check.window" when the window holds no samples.
double SimStrokeTime(const sim::Trajectory& trajectory, int joint_column, const StrokeWindow& window);

// The stroke instant of a per-frame signal (value[i] for the frame shown at frame_times_s[i], already in the
// stroke's direction and from rest). Only the values within 0.1 s of the window are used.
double FrameStrokeTime(const std::vector<double>& frame_times_s, const std::vector<double>& value,
                       const StrokeWindow& window);
// Index of the time nearest t in increasing times (the earlier one on a tie); times must not be empty.
size_t NearestIndex(const std::vector<double>& times, double t);

}  // namespace gesture::check
