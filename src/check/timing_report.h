// timing.json: for every scheduled gesture, the word onset, the planned stroke, and the stroke measured from
// the simulation (and from the frames when they were rendered), with its band. Format: docs/timing-format.md.
//
//   std::vector<PlannedStroke> planned = ...;          // from the timeline
//   TimingReport report = MeasureTimings(planned, playback_result, model);
//   WriteFileAtomic("timing.json", TimingReportToJson(report).dump(2));
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "check/stroke.h"
#include "render/playback.h"
#include "sim/sim.h"

namespace gesture::check {

struct PlannedStroke {
  std::string word;
  int word_index = 0;
  double word_onset_ms = 0.0;
  std::string clip;
  std::string stroke_joint;
  int stroke_direction = 0;       // +1 / -1: the stroke is a maximum / minimum of the stroke joint; 0: unknown
  double start_ms = 0.0;          // clip start in playback time
  double planned_stroke_ms = 0.0;
  double end_ms = 0.0;            // clip end (or cut point)
};

struct MeasuredStroke {
  PlannedStroke planned;
  double sim_stroke_ms = 0.0;
  double delta_ms = 0.0;                    // sim_stroke_ms - word_onset_ms
  Band band = Band::kMiss;
  std::optional<double> frame_stroke_ms;    // from the rendered frames, when available
  std::optional<double> frame_delta_ms;
};

struct TimingSummary {
  int gestures = 0;
  int tight = 0;
  int lenient = 0;  // within lenient but not tight
  int miss = 0;
  double mean_delta_ms = 0.0;
  double max_abs_delta_ms = 0.0;
  double mean_sim_lag_ms = 0.0;             // mean sim_stroke - planned_stroke (actuator tracking lag)
  std::optional<double> max_sim_frame_disagreement_ms;
  double frame_period_ms = 0.0;
  bool pass = false;                        // every gesture within the lenient band
};

struct TimingReport {
  std::vector<MeasuredStroke> gestures;
  TimingSummary summary;
  BandParams bands;
};

struct MeasureParams {
  BandParams bands;
  // The peak is searched from the planned stroke minus this to the planned stroke plus `search_after_ms`,
  // clipped to the clip's [start, end]: wide enough for the actuators' tracking lag, narrow enough to stay off
  // the neighbouring gestures.
  double search_before_ms = 250.0;
  double search_after_ms = 300.0;
  // When the robot is in its rest pose (the reference of every displacement): the start of playback, before
  // any gesture, with the home keyframe and the idle layer only.
  double rest_time_s = 0.0;
};

TimingReport MeasureTimings(const std::vector<PlannedStroke>& planned, const render::PlaybackResult& playback,
                            double fps, const MeasureParams& params = {});

nlohmann::json TimingReportToJson(const TimingReport& report);

}  // namespace gesture::check
