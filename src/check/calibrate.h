// Stroke-lag calibration: how much later than commanded does the robot's stroke happen, per clip?
// Position actuators track with a lag (Haru: ~150 ms to 90% of a step), so a clip started exactly at
// onset + lead - stroke would peak late. A realizer that knows its robot starts each clip earlier by the lag;
// this measures it the same way timing.json measures strokes (peak displacement of the stroke joint), by playing
// every clip of the library alone in the simulation (no rendering: ~0.2 s for the shipped library).
//
//   std::map<std::string, double> lag = CalibrateStrokeLag(model, library);   // clip name -> ms
//   schedule_params.stroke_lag_ms = lag;
#pragma once

#include <map>
#include <string>

#include "animation/library.h"
#include "check/stroke.h"
#include "sim/sim.h"

namespace gesture::check {

struct CalibrationParams {
  double lead_in_s = 0.3;  // home pose before the clip starts
  double tail_s = 0.5;     // after the clip ends
  // Peak search from the commanded stroke to this much after it: slow clips (a droop that holds) peak late.
  double search_after_s = 0.8;
  double top_share = StrokeWindow{}.top_share;  // the stroke's arrival rule (check/stroke.h)
};

// animation::Clip::StrokeDirection (+1 maximum, -1 minimum, 0 neither), as the stroke window wants it.
inline int StrokeDirection(const animation::Clip& clip) { return clip.StrokeDirection(); }

// Throws Error "sim.unknown_joint" when a clip moves a joint the model does not have.
double MeasureClipStrokeLag(const sim::SimModel& model, const animation::Clip& clip,
                            const CalibrationParams& params = {});
std::map<std::string, double> CalibrateStrokeLag(const sim::SimModel& model, const animation::Library& library,
                                                 const CalibrationParams& params = {});

struct BeatLagParams {
  int beats = 8;                // beats played (at least 3), strength 1
  double spacing_factor = 1.5;  // x the style's min_spacing_ms apart: a typical spacing (the lag grows with it)
  double lead_in_s = 0.5;       // home pose before the first
  double tail_s = 0.6;          // after the last one's settle
};

// How much later than commanded the robot's motion turns on a beat of `style` (the beat layer's actuator lag,
// docs/scheduling.md "Beat layer"): the style's beats played alone; at each beat but the run's first and last
// (which leave and reach home), the minimum of the summed speed of the style's joints (each divided by its
// amplitude) from a quarter spacing before the key to half a spacing after it; the median of those minus the keys,
// in ms. Throws Error "sim.unknown_joint" for a joint the model does not have.
double MeasureBeatLag(const sim::SimModel& model, const animation::BeatStyle& style, const BeatLagParams& params = {});

}  // namespace gesture::check
