// Measuring a played timeline: for every planned stroke, the stroke found in the simulation (and in the frames
// when they were rendered), assembled into a report::TimingReport (timing.json, src/report/timing_report.h).
//
//   std::vector<report::PlannedStroke> planned = ...;          // from the timeline
//   report::TimingReport r = check::MeasureTimings(planned, playback_result, fps);
//   WriteFileAtomic("timing.json", report::TimingReportToJson(r).dump(2) + "\n");
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "check/stroke.h"
#include "core/error.h"
#include "render/playback.h"
#include "report/bands.h"
#include "report/timing_report.h"

namespace gesture::check {

struct MeasureParams {
  report::BandLimits bands;
  // The peak is searched from the planned stroke minus this to the planned stroke plus `search_after_ms`,
  // clipped to the clip's [start, end]; the defaults are the scheduler's window (report/bands.h).
  double search_before_ms = report::kStrokeSearchBeforeMs;
  double search_after_ms = report::kStrokeSearchAfterMs;
  // When the robot is in its rest pose (the reference of every displacement): the start of playback, before
  // any gesture, with the home keyframe and the idle layer only.
  double rest_time_s = 0.0;
};

// From a playback that kept its trajectory: the simulated strokes only (the frames are measured while they are
// rendered, check/stroke_meter.h, which gives the same simulated strokes with the same windows).
report::TimingReport MeasureTimings(const std::vector<report::PlannedStroke>& planned,
                                    const render::PlaybackResult& playback, double fps,
                                    const MeasureParams& params = {});

// Where the stroke of one planned gesture is searched: the planned stroke - search_before_ms to + search_after_ms,
// clipped to the part of the clip that contributes; the reference is params.rest_time_s.
StrokeWindow MeasureWindow(const report::PlannedStroke& planned, const MeasureParams& params);
// Error "check.stroke_joint": the clip names a stroke joint the robot does not have.
Error UnknownStrokeJoint(const report::PlannedStroke& planned);
// One gesture's stroke as the frames show it: its time, or why the frames cannot time it (report::kFrameReason*).
struct FrameStroke {
  std::optional<double> time_s;
  std::string reason;
};

// The report from stroke times measured elsewhere, in seconds, one per planned stroke (frame_strokes empty when
// no frames were measured: every frame stroke is then null for report::kFrameReasonNoVideo). Throws Error
// "check.window" when the counts differ.
report::TimingReport AssembleTimingReport(const std::vector<report::PlannedStroke>& planned,
                                          const std::vector<double>& sim_stroke_s,
                                          const std::vector<FrameStroke>& frame_strokes, double fps,
                                          const MeasureParams& params = {});

}  // namespace gesture::check
