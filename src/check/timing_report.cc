#include "check/timing_report.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gesture::check {

StrokeWindow MeasureWindow(const PlannedStroke& p, const MeasureParams& params) {
  StrokeWindow window;
  window.reference_s = params.rest_time_s;
  window.direction = p.stroke_direction;
  window.begin_s = std::max({p.start_ms, p.entry_ms, p.planned_stroke_ms - params.search_before_ms}) / 1000.0;
  window.end_s = std::min(p.end_ms, p.planned_stroke_ms + params.search_after_ms) / 1000.0;
  return window;
}

Error UnknownStrokeJoint(const PlannedStroke& p) {
  return Error("check.stroke_joint", "clip '" + p.clip + "' names stroke joint '" + p.stroke_joint +
                                         "', which the robot does not have");
}

TimingReport AssembleTimingReport(const std::vector<PlannedStroke>& planned, const std::vector<double>& sim_stroke_s,
                                  const std::vector<double>& frame_stroke_s, double fps, const MeasureParams& params) {
  if (sim_stroke_s.size() != planned.size() || (!frame_stroke_s.empty() && frame_stroke_s.size() != planned.size())) {
    throw Error("check.window", "expected one measured stroke per planned stroke (" + std::to_string(planned.size()) +
                                    "), got " + std::to_string(sim_stroke_s.size()));
  }
  TimingReport report;
  report.bands = params.bands;
  TimingSummary& summary = report.summary;
  summary.frame_period_ms = 1000.0 / fps;
  double delta_sum = 0.0, lag_sum = 0.0;
  for (size_t i = 0; i < planned.size(); ++i) {
    const PlannedStroke& p = planned[i];
    MeasuredStroke m;
    m.planned = p;
    m.sim_stroke_ms = 1000.0 * sim_stroke_s[i];
    m.delta_ms = m.sim_stroke_ms - p.word_onset_ms;
    m.band = Classify(m.delta_ms, params.bands);
    if (!frame_stroke_s.empty()) {
      m.frame_stroke_ms = 1000.0 * frame_stroke_s[i];
      m.frame_delta_ms = *m.frame_stroke_ms - p.word_onset_ms;
      const double disagreement = std::abs(*m.frame_stroke_ms - m.sim_stroke_ms);
      summary.max_sim_frame_disagreement_ms = std::max(summary.max_sim_frame_disagreement_ms.value_or(0.0), disagreement);
    }
    switch (m.band) {
      case Band::kTight: ++summary.tight; break;
      case Band::kLenient: ++summary.lenient; break;
      case Band::kMiss: ++summary.miss; break;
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
  summary.pass = summary.miss == 0;
  return report;
}

TimingReport MeasureTimings(const std::vector<PlannedStroke>& planned, const render::PlaybackResult& playback,
                            double fps, const MeasureParams& params) {
  const bool have_frames = !playback.thumbnails.empty();
  std::vector<double> sim_s, frame_s;
  for (const PlannedStroke& p : planned) {
    const int column = playback.trajectory.JointColumn(p.stroke_joint);
    if (column < 0) throw UnknownStrokeJoint(p);
    const StrokeWindow window = MeasureWindow(p, params);
    sim_s.push_back(SimStrokeTime(playback.trajectory, column, window));
    if (have_frames) frame_s.push_back(FrameStrokeTime(playback.frame_times_s, playback.thumbnails, window));
  }
  return AssembleTimingReport(planned, sim_s, frame_s, fps, params);
}

namespace {
double Round1(double v) { return std::round(v * 10.0) / 10.0; }
nlohmann::json Round3OrNull(const std::optional<double>& v) {
  return v ? nlohmann::json(std::round(*v * 1000.0) / 1000.0) : nlohmann::json();
}
}  // namespace

nlohmann::json TimingReportToJson(const TimingReport& report) {
  nlohmann::json gestures = nlohmann::json::array();
  for (const MeasuredStroke& m : report.gestures) {
    nlohmann::json g = {{"word", m.planned.word},
                        {"word_index", m.planned.word_index},
                        {"word_onset_ms", Round1(m.planned.word_onset_ms)},
                        {"clip", m.planned.clip},
                        {"stroke_joint", m.planned.stroke_joint},
                        {"start_ms", Round1(m.planned.start_ms)},
                        {"planned_stroke_ms", Round1(m.planned.planned_stroke_ms)},
                        {"sim_stroke_ms", Round1(m.sim_stroke_ms)},
                        {"delta_ms", Round1(m.delta_ms)},
                        {"band", BandName(m.band)}};
    if (m.frame_stroke_ms) {
      g["frame_stroke_ms"] = Round1(*m.frame_stroke_ms);
      g["frame_delta_ms"] = Round1(*m.frame_delta_ms);
    } else {
      g["frame_stroke_ms"] = nullptr;
      g["frame_delta_ms"] = nullptr;
    }
    gestures.push_back(std::move(g));
  }
  const TimingSummary& s = report.summary;
  nlohmann::json summary = {{"gestures", s.gestures},
                            {"tight", s.tight},
                            {"lenient", s.lenient},
                            {"miss", s.miss},
                            {"mean_delta_ms", Round1(s.mean_delta_ms)},
                            {"max_abs_delta_ms", Round1(s.max_abs_delta_ms)},
                            {"mean_sim_lag_ms", Round1(s.mean_sim_lag_ms)},
                            {"frame_period_ms", Round1(s.frame_period_ms)},
                            {"pass", s.pass},
                            {"bands",
                             {{"tight_ms", {report.bands.tight_min_ms, report.bands.tight_max_ms}},
                              {"lenient_abs_ms", report.bands.lenient_abs_ms}}}};
  summary["max_sim_frame_disagreement_ms"] =
      s.max_sim_frame_disagreement_ms ? nlohmann::json(Round1(*s.max_sim_frame_disagreement_ms)) : nlohmann::json();
  if (s.sync) {
    summary["beat_consistency"] = Round3OrNull(s.sync->beat_consistency);
    summary["beat_align"] = Round3OrNull(s.sync->beat_align);
    summary["sync_counts"] = {{"audio_onsets", s.sync->audio_onsets},
                              {"bc_motion_beats", s.sync->bc_motion_beats},
                              {"beat_align_motion_beats", s.sync->beat_align_motion_beats},
                              {"joints", s.sync->joints}};
  }
  return {{"gestures", std::move(gestures)}, {"summary", std::move(summary)}};
}

}  // namespace gesture::check
