// The timeline a render plays: schedule::BuildTimeline, checked against the physics. The scheduler plans blends
// (co-articulation, docs/scheduling.md rules 3 and 5) on commanded targets and calibrated per-clip lags; a robot
// that starts a gesture from another stroke can lag differently. So the timeline is played once in the
// simulation (no rendering), each stroke is measured as timing.json measures it, and a blended or late-entered
// gesture whose stroke misses the tight band is dropped (stroke_unreachable, with the measured delta), and the
// rest is scheduled again.
//
//   VerifiedTimeline v = BuildVerifiedTimeline(model, predictions, words, emotion, library, params);
//   v.timeline  // what to play; v.unreachable: the words dropped so, v.rounds: simulations run
#pragma once

#include <vector>

#include "animation/library.h"
#include "check/measure.h"
#include "core/emotion.h"
#include "core/types.h"
#include "render/playback.h"
#include "schedule/timeline.h"
#include "sim/sim.h"

namespace gesture::pipeline {

struct VerifiedTimeline {
  schedule::Timeline timeline;
  std::vector<int> unreachable;  // word indices whose blended stroke missed the tight band in the simulation
  int rounds = 0;                // verification playbacks run (0 when nothing was blended)
};

struct VerifyParams {
  int max_rounds = 3;  // at most this many simulations; the last timeline is kept either way
};

// The planned strokes of a timeline, as the timing check measures them.
std::vector<report::PlannedStroke> PlannedStrokes(const schedule::Timeline& timeline);

// Plays `timeline` on `model` through render::Play: at every step the timeline's pose becomes the targets of the
// joints the model has (timeline joints it lacks are left out) and its left eye's colour both screens' colour
// (the renderer colours both alike). The one playback of a timeline: rendering, verification and tests.
render::PlaybackResult PlayTimeline(const sim::SimModel& model, const schedule::Timeline& timeline,
                                    const render::PlaybackParams& playback, const render::RenderParams& render_params,
                                    const std::vector<render::PlaybackObserver*>& observers = {});

VerifiedTimeline BuildVerifiedTimeline(const sim::SimModel& model, const std::vector<WordPrediction>& predictions,
                                       const std::vector<WordTiming>& words, Emotion emotion,
                                       const animation::Library& library, schedule::ScheduleParams params,
                                       const VerifyParams& verify = {});

}  // namespace gesture::pipeline
