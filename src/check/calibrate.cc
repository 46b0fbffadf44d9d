#include "check/calibrate.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "check/stroke.h"
#include "core/error.h"
#include "render/playback.h"

namespace gesture::check {

double MeasureClipStrokeLag(const sim::SimModel& model, const animation::Clip& clip, const CalibrationParams& params) {
  std::vector<int> joint_of_track;
  for (const animation::Track& track : clip.tracks()) joint_of_track.push_back(model.JointIndex(track.joint));
  const int stroke_column = model.JointIndex(clip.stroke_joint());
  animation::ClipSample sample;
  const auto result =
      render::Play(model, {.duration_s = params.lead_in_s + clip.duration_s() + params.tail_s, .render = false}, {},
                   [&](double t, render::MotionCommand& command) {
                     std::fill(command.targets.begin(), command.targets.end(), 0.0);
                     const double local = t - params.lead_in_s;
                     if (local < 0.0 || local > clip.duration_s()) return;
                     clip.Sample(local, sample);
                     for (size_t i = 0; i < joint_of_track.size(); ++i) {
                       command.targets[static_cast<size_t>(joint_of_track[i])] = sample.values[i];
                     }
                   });
  const double planned_s = params.lead_in_s + clip.sync().stroke;
  const StrokeWindow window{.reference_s = 0.0,
                            .begin_s = std::max(params.lead_in_s, planned_s - 0.25),
                            .end_s = std::min(params.lead_in_s + clip.duration_s(), planned_s + params.search_after_s),
                            .direction = StrokeDirection(clip),
                            .top_share = params.top_share};
  return 1000.0 * (SimStrokeTime(result.trajectory, stroke_column, window) - planned_s);
}

std::map<std::string, double> CalibrateStrokeLag(const sim::SimModel& model, const animation::Library& library,
                                                 const CalibrationParams& params) {
  std::map<std::string, double> lag;
  for (const animation::ClipPtr& clip : library.all_clips()) {
    if (clip == library.idle()) continue;
    lag[clip->name()] = MeasureClipStrokeLag(model, *clip, params);
  }
  return lag;
}

double MeasureBeatLag(const sim::SimModel& model, const animation::BeatStyle& style, const BeatLagParams& params) {
  const double spacing_ms = params.spacing_factor * style.min_spacing_ms;
  std::vector<animation::BeatInstant> instants;
  const double first_ms = 1000.0 * params.lead_in_s + style.settle_ms;
  for (int k = 0; k < std::max(3, params.beats); ++k) instants.push_back({.time_ms = first_ms + k * spacing_ms});
  const animation::BeatCurve curve = animation::BuildBeatCurve(style, instants);
  std::vector<int> joints;
  for (const animation::BeatJoint& b : style.joints) joints.push_back(model.JointIndex(b.joint));
  const double end_s = (instants.back().time_ms + style.settle_ms) / 1000.0 + params.tail_s;
  const auto result =
      render::Play(model, {.duration_s = end_s, .render = false}, {}, [&](double t, render::MotionCommand& command) {
        std::fill(command.targets.begin(), command.targets.end(), 0.0);
        const double w = curve.WeightAt(1000.0 * t);
        for (size_t k = 0; k < joints.size(); ++k)
          command.targets[static_cast<size_t>(joints[k])] = w * style.joints[k].amplitude;
      });
  const sim::Trajectory& tr = result.trajectory;
  std::vector<int> columns;
  for (const animation::BeatJoint& b : style.joints) columns.push_back(tr.JointColumn(b.joint));
  auto speed = [&](size_t i) {
    double s = 0.0;
    for (size_t k = 0; k < columns.size(); ++k)
      s += std::abs(tr.velocity[i][static_cast<size_t>(columns[k])] / style.joints[k].amplitude);
    return s;
  };
  // The run's first and last beats leave and reach home, where the robot rests: only the turns between count.
  std::vector<double> lags;
  for (size_t b = 1; b + 1 < instants.size(); ++b) {
    const double key = instants[b].time_ms;
    double best = 1e300, best_ms = -1.0;
    for (size_t i = 0; i < tr.time_s.size(); ++i) {
      const double t_ms = 1000.0 * tr.time_s[i];
      if (t_ms < key - 0.25 * spacing_ms || t_ms > key + 0.5 * spacing_ms) continue;
      if (const double s = speed(i); s < best) best = s, best_ms = t_ms;
    }
    if (best_ms < 0.0)
      throw Error("check.beat_lag", "the beat at " + std::to_string(key) + " ms shows no turn in the simulation");
    lags.push_back(best_ms - key);
  }
  std::sort(lags.begin(), lags.end());
  return lags[lags.size() / 2];
}

}  // namespace gesture::check
