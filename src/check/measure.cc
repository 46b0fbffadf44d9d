#include "check/measure.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gesture::check {

StrokeWindow MeasureWindow(const report::PlannedStroke& p, const MeasureParams& params) {
  StrokeWindow window;
  window.reference_s = params.rest_time_s;
  window.direction = p.stroke_direction;
  window.begin_s = std::max({p.start_ms, p.entry_ms, p.planned_stroke_ms - params.search_before_ms}) / 1000.0;
  window.end_s = std::min(p.end_ms, p.planned_stroke_ms + params.search_after_ms) / 1000.0;
  return window;
}

Error UnknownStrokeJoint(const report::PlannedStroke& p) {
  return Error("check.stroke_joint",
               "clip '" + p.clip + "' names stroke joint '" + p.stroke_joint + "', which the robot does not have");
}

report::TimingReport AssembleTimingReport(const std::vector<report::PlannedStroke>& planned,
                                          const std::vector<double>& sim_stroke_s,
                                          const std::vector<FrameStroke>& frame_strokes, double fps,
                                          const MeasureParams& params) {
  if (sim_stroke_s.size() != planned.size() || (!frame_strokes.empty() && frame_strokes.size() != planned.size())) {
    throw Error("check.window", "expected one measured stroke per planned stroke (" + std::to_string(planned.size()) +
                                    "), got " + std::to_string(sim_stroke_s.size()));
  }
  report::TimingReport report;
  report.bands = params.bands;
  report::TimingSummary& summary = report.summary;
  summary.frame_period_ms = 1000.0 / fps;
  double delta_sum = 0.0, lag_sum = 0.0;
  for (size_t i = 0; i < planned.size(); ++i) {
    const report::PlannedStroke& p = planned[i];
    report::MeasuredStroke m;
    m.planned = p;
    m.sim_stroke_ms = 1000.0 * sim_stroke_s[i];
    m.delta_ms = m.sim_stroke_ms - p.word_onset_ms;
    m.band = report::Classify(m.delta_ms, params.bands);
    if (frame_strokes.empty()) {
      m.frame_reason = report::kFrameReasonNoVideo;
    } else if (frame_strokes[i].time_s) {
      m.frame_stroke_ms = 1000.0 * *frame_strokes[i].time_s;
      m.frame_delta_ms = *m.frame_stroke_ms - p.word_onset_ms;
      const double disagreement = std::abs(*m.frame_stroke_ms - m.sim_stroke_ms);
      summary.max_sim_frame_disagreement_ms =
          std::max(summary.max_sim_frame_disagreement_ms.value_or(0.0), disagreement);
    } else {
      m.frame_reason = frame_strokes[i].reason;
      ++summary.frames_unmeasured;
    }
    switch (m.band) {
      case report::Band::kTight: ++summary.tight; break;
      case report::Band::kLenient: ++summary.lenient; break;
      case report::Band::kMiss: ++summary.miss; break;
    }
    delta_sum += m.delta_ms;
    lag_sum += m.sim_stroke_ms - p.planned_stroke_ms;
    summary.max_abs_delta_ms = std::max(summary.max_abs_delta_ms, std::abs(m.delta_ms));
    report.gestures.push_back(std::move(m));
  }
  summary.gestures = static_cast<int>(report.gestures.size());
  if (summary.gestures > 0) {
    summary.mean_delta_ms = delta_sum / summary.gestures;
    summary.mean_sim_lag_ms = lag_sum / summary.gestures;
  }
  summary.pass = report::TimingReportPasses(report);
  return report;
}

report::TimingReport MeasureTimings(const std::vector<report::PlannedStroke>& planned,
                                    const render::PlaybackResult& playback, double fps, const MeasureParams& params) {
  std::vector<double> sim_s;
  for (const report::PlannedStroke& p : planned) {
    const int column = playback.trajectory.JointColumn(p.stroke_joint);
    if (column < 0) throw UnknownStrokeJoint(p);
    const StrokeWindow window = MeasureWindow(p, params);
    sim_s.push_back(SimStrokeTime(playback.trajectory, column, window));
  }
  return AssembleTimingReport(planned, sim_s, {}, fps, params);
}

}  // namespace gesture::check
