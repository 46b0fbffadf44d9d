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

#include "animation/clip.h"
#include "check/stroke.h"
#include "core/error.h"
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
  double entry_ms = 0.0;          // the robot leaves the previous gesture here (after start_ms when co-articulated:
                                  // the hand-over plus the clip's actuator lag); the search starts no earlier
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

// The render's speech/motion synchrony scores (docs/timing-checks.md, "Synchrony metrics"): reported, never a
// pass/fail criterion. The pipeline fills them in from speech.wav and the simulated trajectory.
struct SyncSummary {
  std::optional<double> beat_consistency;  // BEAT/EMAGE BC; nullopt when the audio has no onsets or no joint moved
  std::optional<double> beat_align;        // AIST++ BeatAlign; nullopt when the audio has no onsets
  int audio_onsets = 0;
  int bc_motion_beats = 0;                 // per-joint motion beats, summed over the joints
  int beat_align_motion_beats = 0;         // kinetic-envelope motion beats
  int joints = 0;                          // moving joints both scores used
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
  std::optional<SyncSummary> sync;          // written as beat_consistency, beat_align, ... when set
};

struct TimingReport {
  std::vector<MeasuredStroke> gestures;
  TimingSummary summary;
  BandParams bands;
};

struct MeasureParams {
  BandParams bands;
  // The peak is searched from the planned stroke minus this to the planned stroke plus `search_after_ms`,
  // clipped to the clip's [start, end]; the defaults are the scheduler's window (animation/clip.h).
  double search_before_ms = animation::kStrokeSearchBeforeMs;
  double search_after_ms = animation::kStrokeSearchAfterMs;
  // When the robot is in its rest pose (the reference of every displacement): the start of playback, before
  // any gesture, with the home keyframe and the idle layer only.
  double rest_time_s = 0.0;
};

// From a playback that kept its trajectory (and its frames, PlaybackParams::thumbnail_factor > 0). Long renders
// measure while they play instead (check/stroke_meter.h), with the same windows and the same results.
TimingReport MeasureTimings(const std::vector<PlannedStroke>& planned, const render::PlaybackResult& playback,
                            double fps, const MeasureParams& params = {});

// Where the stroke of one planned gesture is searched: the planned stroke - search_before_ms to + search_after_ms,
// clipped to the part of the clip that contributes; the reference is params.rest_time_s.
StrokeWindow MeasureWindow(const PlannedStroke& planned, const MeasureParams& params);
// Error "check.stroke_joint": the clip names a stroke joint the robot does not have.
Error UnknownStrokeJoint(const PlannedStroke& planned);
// The report from stroke times measured elsewhere, in seconds, one per planned stroke (frame_stroke_s empty when
// no frames were measured). Throws Error "check.window" when the counts differ.
TimingReport AssembleTimingReport(const std::vector<PlannedStroke>& planned, const std::vector<double>& sim_stroke_s,
                                  const std::vector<double>& frame_stroke_s, double fps,
                                  const MeasureParams& params = {});

nlohmann::json TimingReportToJson(const TimingReport& report);

}  // namespace gesture::check
