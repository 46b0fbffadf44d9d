#include "pipeline/verified_timeline.h"

#include <algorithm>

#include "check/calibrate.h"
#include "check/stroke_meter.h"
#include "core/format.h"
#include "render/playback.h"
#include "report/bands.h"

namespace gesture::pipeline {

namespace {

bool Blended(const schedule::ScheduledGesture& g) {
  return g.coarticulated_from >= 0 || g.entry_ms > g.start_ms || g.adjustment == schedule::kAdjustBlendedIntoNext;
}

// Plays the timeline in the simulation and measures every stroke.
report::TimingReport Simulate(const sim::SimModel& model, const schedule::Timeline& timeline) {
  check::StrokeMeter meter(PlannedStrokes(timeline), model);
  PlayTimeline(model, timeline, {.duration_s = timeline.duration_s(), .render = false, .record_trajectory = false}, {},
               {&meter});
  return meter.Report(30.0);
}

}  // namespace

render::PlaybackResult PlayTimeline(const sim::SimModel& model, const schedule::Timeline& timeline,
                                    const render::PlaybackParams& playback, const render::RenderParams& render_params,
                                    const std::vector<render::PlaybackObserver*>& observers) {
  std::vector<int> model_joint;
  for (const std::string& name : timeline.joint_names()) model_joint.push_back(model.JointIndex(name));
  schedule::TimelineSample pose;
  return render::Play(
      model, playback, render_params,
      [&](double t, render::MotionCommand& command) {
        timeline.Sample(t, pose);
        for (size_t i = 0; i < pose.positions.size(); ++i) {
          if (model_joint[i] >= 0) command.targets[static_cast<size_t>(model_joint[i])] = pose.positions[i];
        }
        command.eye_color = render::Rgba{static_cast<float>(pose.eyes.left.r), static_cast<float>(pose.eyes.left.g),
                                         static_cast<float>(pose.eyes.left.b), 1.0f};
      },
      observers);
}

std::vector<report::PlannedStroke> PlannedStrokes(const schedule::Timeline& timeline) {
  std::vector<report::PlannedStroke> planned;
  for (const schedule::ScheduledGesture& g : timeline.gestures()) {
    planned.push_back({.word = g.word,
                       .word_index = g.word_index,
                       .word_onset_ms = g.word_onset_ms,
                       .clip = g.clip,
                       .stroke_joint = g.clip_ptr->stroke_joint(),
                       .stroke_direction = check::StrokeDirection(*g.clip_ptr),
                       .start_ms = g.start_ms,
                       // The robot follows its targets about stroke_lag_ms late, so it leaves the previous
                       // gesture's stroke that much after the hand-over: search this stroke from there.
                       .entry_ms = g.entry_ms > g.start_ms ? g.entry_ms + g.stroke_lag_ms : g.start_ms,
                       .planned_stroke_ms = g.planned_stroke_ms,
                       .end_ms = g.end_ms});
  }
  return planned;
}

VerifiedTimeline BuildVerifiedTimeline(const sim::SimModel& model, const std::vector<WordPrediction>& predictions,
                                       const std::vector<WordTiming>& words, Emotion emotion,
                                       const animation::Library& library, schedule::ScheduleParams params,
                                       const VerifyParams& verify) {
  VerifiedTimeline out{schedule::BuildTimeline(predictions, words, emotion, library, params), {}, 0};
  while (params.coarticulate && out.rounds < verify.max_rounds) {
    const auto& gestures = out.timeline.gestures();
    if (std::none_of(gestures.begin(), gestures.end(), Blended)) break;
    const report::TimingReport report = Simulate(model, out.timeline);
    ++out.rounds;
    bool missed = false;
    for (size_t i = 0; i < gestures.size() && i < report.gestures.size(); ++i) {
      const report::MeasuredStroke& m = report.gestures[i];
      if (!Blended(gestures[i]) || m.band == report::Band::kTight) continue;
      params.unreachable_words[gestures[i].word_index] =
          "blended, the simulated robot's stroke lands " + FormatSignedFixed(m.delta_ms, 1) +
          " ms from the word onset, outside the tight band [-160, 0] (verification playback " +
          std::to_string(out.rounds) + ")";
      out.unreachable.push_back(gestures[i].word_index);
      missed = true;
    }
    if (!missed) break;
    out.timeline = schedule::BuildTimeline(predictions, words, emotion, library, params);
  }
  std::sort(out.unreachable.begin(), out.unreachable.end());
  return out;
}

}  // namespace gesture::pipeline
