#include "check/timing_report.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gesture::check {

TimingReport MeasureTimings(const std::vector<PlannedStroke>& planned, const render::PlaybackResult& playback,
                            double fps, const MeasureParams& params) {
  TimingReport report;
  report.bands = params.bands;
  TimingSummary& summary = report.summary;
  summary.frame_period_ms = 1000.0 / fps;
  const bool have_frames = !playback.thumbnails.empty();
  double delta_sum = 0.0, lag_sum = 0.0;
  for (const PlannedStroke& p : planned) {
    const int column = playback.trajectory.JointColumn(p.stroke_joint);
    if (column < 0) {
      throw Error("check.stroke_joint", "clip '" + p.clip + "' names stroke joint '" + p.stroke_joint +
                                            "', which the robot does not have");
    }
    StrokeWindow window;
    window.reference_s = params.rest_time_s;
    window.direction = p.stroke_direction;
    window.begin_s = std::max(p.start_ms, p.planned_stroke_ms - params.search_before_ms) / 1000.0;
    window.end_s = std::min(p.end_ms, p.planned_stroke_ms + params.search_after_ms) / 1000.0;
    MeasuredStroke m;
    m.planned = p;
    m.sim_stroke_ms = 1000.0 * SimStrokeTime(playback.trajectory, column, window);
    m.delta_ms = m.sim_stroke_ms - p.word_onset_ms;
    m.band = Classify(m.delta_ms, params.bands);
    if (have_frames) {
      m.frame_stroke_ms = 1000.0 * FrameStrokeTime(playback.frame_times_s, playback.thumbnails, window);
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

namespace {
double Round1(double v) { return std::round(v * 10.0) / 10.0; }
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
  return {{"gestures", std::move(gestures)}, {"summary", std::move(summary)}};
}

}  // namespace gesture::check
