#include "pipeline/verified_timeline.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "animation/library.h"
#include "check/calibrate.h"
#include "check/stroke_meter.h"
#include "render/playback.h"

namespace gesture::pipeline {
namespace {

const std::string kRoot = GESTURE_SOURCE_ROOT;

bool Blended(const schedule::ScheduledGesture& g) {
  return g.coarticulated_from >= 0 || g.entry_ms > g.start_ms || g.adjustment == schedule::kAdjustBlendedIntoNext;
}

report::TimingReport Measure(const sim::SimModel& model, const schedule::Timeline& tl) {
  check::StrokeMeter meter(PlannedStrokes(tl), model);
  PlayTimeline(model, tl, {.duration_s = tl.duration_s(), .render = false, .record_trajectory = false}, {}, {&meter});
  return meter.Report(30.0);
}

// "The huge wave crashed on the tiny boat." as espeak-ng speaks it, with the shipped model's surprise placements:
// five close, weak gestures, the case co-articulation is for.
TEST(VerifiedTimelineTest, EveryBlendThatIsPlayedLandsInTheTightBandOnTheRobot) {
  const sim::SimModel model = sim::SimModel::Load(kRoot + "/robots/haru/scene.xml");
  const animation::Library library = animation::LoadLibrary(
      kRoot + "/animations/library.json", animation::LoadRobotLimits(kRoot + "/robots/haru/haru.urdf"));
  const std::vector<std::string> text = {"The", "huge", "wave", "crashed", "on", "the", "tiny", "boat"};
  const std::vector<double> onset = {0.0, 129.705, 484.49, 785.533, 1207.619, 1299.991, 1438.549, 1778.367, 2200.0};
  const std::vector<double> intensity = {0.02, 0.277, 0.213, 0.253, 0.029, 0.02, 0.266, 0.377};
  std::vector<WordTiming> words;
  std::vector<WordPrediction> predictions;
  for (size_t i = 0; i < text.size(); ++i) {
    words.push_back({.text = text[i], .start_ms = onset[i], .end_ms = onset[i + 1]});
    predictions.push_back({.word = text[i],
                           .word_index = static_cast<int>(i),
                           .placement = intensity[i] > 0.1,
                           .intensity = intensity[i]});
  }
  schedule::ScheduleParams params;
  params.audio_end_ms = 2547.574;
  params.stroke_lag_ms = check::CalibrateStrokeLag(model, library);
  const VerifiedTimeline v = BuildVerifiedTimeline(model, predictions, words, Emotion::kSurprise, library, params);

  const schedule::Timeline plain = schedule::BuildTimeline(predictions, words, Emotion::kSurprise, library, params);
  ASSERT_TRUE(std::any_of(plain.gestures().begin(), plain.gestures().end(), Blended)) << "nothing to verify";
  EXPECT_GE(v.rounds, 1);
  // The verified timeline's blended gestures all land tight on the simulated robot.
  const report::TimingReport report = Measure(model, v.timeline);
  ASSERT_EQ(report.gestures.size(), v.timeline.gestures().size());
  for (size_t i = 0; i < report.gestures.size(); ++i) {
    if (Blended(v.timeline.gestures()[i]))
      EXPECT_EQ(report.gestures[i].band, report::Band::kTight) << v.timeline.gestures()[i].word;
  }
  // What verification dropped is recorded with its reason, and nothing else went.
  for (int w : v.unreachable) {
    bool recorded = false;
    for (const auto& d : v.timeline.dropped())
      recorded |= d.word_index == w && d.reason_id == schedule::kDropUnreachable &&
                  d.reason.find("simulated robot's stroke") != std::string::npos;
    EXPECT_TRUE(recorded) << w;
    for (const auto& g : v.timeline.gestures()) EXPECT_NE(g.word_index, w);
  }
  EXPECT_GE(v.timeline.gestures().size(), 1u);
}

TEST(VerifiedTimelineTest, NothingBlendedNeedsNoSimulation) {
  const sim::SimModel model = sim::SimModel::Load(kRoot + "/robots/haru/scene.xml");
  const animation::Library library = animation::LoadLibrary(
      kRoot + "/animations/library.json", animation::LoadRobotLimits(kRoot + "/robots/haru/haru.urdf"));
  const std::vector<WordTiming> words = {{.text = "far", .start_ms = 1000, .end_ms = 1300},
                                         {.text = "apart", .start_ms = 4000, .end_ms = 4300}};
  const std::vector<WordPrediction> predictions = {
      {.word = "far", .word_index = 0, .placement = true, .intensity = 0.9},
      {.word = "apart", .word_index = 1, .placement = true, .intensity = 0.9}};
  schedule::ScheduleParams params;
  params.audio_end_ms = 6000;
  const VerifiedTimeline v = BuildVerifiedTimeline(model, predictions, words, Emotion::kJoy, library, params);
  EXPECT_EQ(v.rounds, 0);
  EXPECT_EQ(v.timeline.gestures().size(), 2u);
  EXPECT_TRUE(v.unreachable.empty());
}

}  // namespace
}  // namespace gesture::pipeline
