#include "check/calibrate.h"

#include "check/stroke.h"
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

}  // namespace gesture::check
