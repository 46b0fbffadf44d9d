// The beat layer: which beat events get a beat (strength, spacing, the audio's ends, the iconic gestures'
// windows), the curve through them (runs, lag), and how Timeline::Sample adds it under the gestures.
#include "schedule/beat_layer.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/file_util.h"
#include "schedule/timeline.h"
#include "support/temp_dir.h"
#include "test_library.h"

namespace gesture::schedule {
namespace {

using testing::Predictions;
using testing::ShippedLibrary;
using testing::Timings;
using testing::W;

// A joint no anger clip and no idle track moves, so the layer's own motion is all there is on it.
animation::BeatStyle Style() {
  animation::BeatStyle s;
  s.joints = {{"left_eye_yaw", 0.05}};
  s.min_spacing_ms = 300;
  s.min_strength = 0.3;
  s.rebound = -0.5;
  s.min_scale = 0.6;
  s.settle_ms = 200;
  s.max_gap_ms = 900;
  return s;
}

// One anger gesture on "won" (2000 ms), 6 s of audio.
Timeline OneGesture(ScheduleParams params = {}) {
  const std::vector<W> words = {{"we", 500, 700}, {"won", 2000, 2300, true, 0.9}, {"it", 2300, 2500}};
  params.audio_end_ms = 6000;
  return BuildTimeline(Predictions(words), Timings(words), Emotion::kAnger, ShippedLibrary(), params);
}

struct Window {
  double from_ms, to_ms;
};

// docs/scheduling.md "Beat layer": [min(ready, planned stroke - 250), max(relax + stroke lag, planned stroke + 300)].
Window GestureWindow(const ScheduledGesture& g) {
  const auto& sync = g.clip_ptr->sync();
  const double ready = std::max(g.entry_ms, g.SyncMs(sync.ready));
  const double relax = std::min(g.end_ms, g.SyncMs(sync.relax)) + g.stroke_lag_ms;
  return {std::min(ready, g.planned_stroke_ms - 250.0), std::max(relax, g.planned_stroke_ms + 300.0)};
}

std::vector<double> Times(const BeatLayer& layer) {
  std::vector<double> out;
  for (const ScheduledBeat& b : layer.beats()) out.push_back(b.time_ms);
  return out;
}

BeatLayer Layer(const std::vector<BeatEvent>& events, const std::vector<ScheduledGesture>& gestures = {},
                const animation::BeatStyle& style = Style(), double lag_ms = 0.0, double audio_end_ms = 6000) {
  return BuildBeatLayer(style, events, gestures, audio_end_ms, OneGesture().joint_names(), {.lag_ms = lag_ms});
}

BeatEvent Event(double time_ms, double strength) { return {time_ms, strength, "onset", -1}; }

TEST(BeatLayerTest, EventsWhoseMotionTouchesAGestureWindowAreSuppressed) {
  const Timeline tl = OneGesture();
  ASSERT_EQ(tl.gestures().size(), 1u);
  const ScheduledGesture& g = tl.gestures()[0];
  const Window w = GestureWindow(g);
  ASSERT_GT(w.from_ms, 500.0 + 300.0 + 199.0) << "room for a beat before the window";
  ASSERT_LT(w.to_ms, 5000.0);
  const std::vector<BeatEvent> events = {
      Event(500, 0.9),                        // far before: plays
      Event(w.from_ms - 199, 0.9),            // its settle reaches 1 ms into the window
      Event(g.planned_stroke_ms, 1.0),        // on the stroke
      Event(w.to_ms + 199, 0.9),              // its approach starts 1 ms before the window ends
      Event(w.to_ms + 201, 0.8),              // clear of it: plays
      Event(g.planned_stroke_ms + 100, 0.1),  // inside, but too weak to count
  };
  const BeatLayer layer = Layer(events, tl.gestures());
  EXPECT_EQ(Times(layer), (std::vector<double>{500, w.to_ms + 201}));
  EXPECT_EQ(layer.suppressed(), 3);
  // Without the gesture the strong ones compete on spacing alone.
  const BeatLayer free = Layer(events);
  EXPECT_EQ(free.suppressed(), 0);
  EXPECT_EQ(Times(free), (std::vector<double>{500, w.from_ms - 199, g.planned_stroke_ms, w.to_ms + 199}));
}

TEST(BeatLayerTest, MinSpacingKeepsTheStrongerAndTheEarlierOnATie) {
  const BeatLayer layer = Layer({Event(1000, 0.5), Event(1200, 0.9), Event(1450, 0.6), Event(1500, 0.55),
                                 Event(2000, 0.9), Event(2299, 0.95), Event(3000, 0.7), Event(3100, 0.7)});
  // 2299 first; 1200; 2000 is 299 ms from 2299; 1450 is 250 ms from 1200; 1500 is exactly 300 ms from it, which
  // is allowed; 1000 is 200 ms from 1200; of the two 0.7s the earlier.
  EXPECT_EQ(Times(layer), (std::vector<double>{1200, 1500, 2299, 3000}));
  EXPECT_EQ(layer.suppressed(), 0) << "spacing is not suppression";
  for (size_t i = 1; i < layer.beats().size(); ++i)
    EXPECT_GE(layer.beats()[i].time_ms - layer.beats()[i - 1].time_ms, Style().min_spacing_ms);
}

TEST(BeatLayerTest, EventsWeakerThanMinStrengthGetNoBeat) {
  const BeatLayer layer = Layer({Event(1000, 0.29), Event(2000, 0.3), Event(3000, 1.0)});
  EXPECT_EQ(Times(layer), (std::vector<double>{2000, 3000}));
  EXPECT_EQ(layer.suppressed(), 0);
  animation::BeatStyle picky = Style();
  picky.min_strength = 0.95;
  EXPECT_EQ(Times(Layer({Event(1000, 0.29), Event(2000, 0.3), Event(3000, 1.0)}, {}, picky)),
            std::vector<double>{3000});
}

// A beat's motion, from its commanded time - settle_ms to its event + settle_ms, lies inside [0, audio end].
TEST(BeatLayerTest, TheMotionStaysInsideTheAudio) {
  // settle 200 and lag 40: the first possible event is at 240 ms, the last at audio end - 200. The stronger
  // events 1 ms further out would win on spacing if they were eligible.
  const BeatLayer layer =
      Layer({Event(239, 1.0), Event(240, 0.5), Event(2800, 0.5), Event(2801, 1.0)}, {}, Style(), 40.0, 3000.0);
  EXPECT_EQ(Times(layer), (std::vector<double>{240, 2800}));
  EXPECT_EQ(layer.suppressed(), 0);
  ASSERT_FALSE(layer.curve().keys().empty());
  EXPECT_DOUBLE_EQ(layer.curve().keys().front().time_ms, 0.0);
  EXPECT_LE(layer.curve().keys().back().time_ms, 3000.0);
}

// A gesture between two beats sends the layer home before it and starts a new run after it, even when the
// beats are closer than max_gap_ms: the curve is exactly 0 over the whole window.
TEST(BeatLayerTest, AGestureBetweenTwoBeatsStartsANewRun) {
  const Timeline tl = OneGesture();
  const Window w = GestureWindow(tl.gestures()[0]);
  animation::BeatStyle style = Style();
  style.max_gap_ms = 5000;  // the gap alone would not split the run
  const std::vector<BeatEvent> events = {Event(w.from_ms - 201, 1.0), Event(w.to_ms + 201, 1.0)};
  const BeatLayer split = Layer(events, tl.gestures(), style);
  ASSERT_EQ(split.beats().size(), 2u);
  for (double t = w.from_ms; t <= w.to_ms; t += 1.0) ASSERT_EQ(split.curve().WeightAt(t), 0.0) << t;
  EXPECT_EQ(split.curve().keys().size(), 6u) << "home, beat, home twice";
  EXPECT_DOUBLE_EQ(split.beats()[0].weight, 1.0);
  EXPECT_DOUBLE_EQ(split.beats()[1].weight, 1.0) << "a new run starts with a down beat";
  // Without the gesture the two beats are one run: the curve rebounds through the same span.
  const BeatLayer joined = Layer(events, {}, style);
  ASSERT_EQ(joined.beats().size(), 2u);
  EXPECT_EQ(joined.curve().keys().size(), 4u);
  EXPECT_DOUBLE_EQ(joined.beats()[1].weight, style.rebound);
  EXPECT_NE(joined.curve().WeightAt(0.5 * (w.from_ms + w.to_ms)), 0.0);
}

TEST(BeatLayerTest, TheLagCommandsEachBeatEarlier) {
  const std::vector<BeatEvent> events = {{1000, 0.5, "stress", 2}, {1400, 1.0, "onset", 3}, {3000, 0.8, "word", 7}};
  const BeatLayer layer = Layer(events, {}, Style(), 40.0);
  EXPECT_DOUBLE_EQ(layer.lag_ms(), 40.0);
  ASSERT_EQ(layer.beats().size(), 3u);
  const int index_in_run[] = {0, 1, 0};  // 3000 is 1600 ms after 1400: a new run
  for (size_t i = 0; i < events.size(); ++i) {
    const ScheduledBeat& b = layer.beats()[i];
    EXPECT_DOUBLE_EQ(b.time_ms, events[i].time_ms) << i;
    EXPECT_DOUBLE_EQ(b.commanded_ms, events[i].time_ms - 40.0) << i;
    EXPECT_DOUBLE_EQ(b.strength, events[i].strength) << i;
    EXPECT_EQ(b.source, events[i].source) << i;
    EXPECT_EQ(b.word_index, events[i].word_index) << i;
    EXPECT_DOUBLE_EQ(b.weight, animation::BeatWeight(Style(), index_in_run[i], b.strength)) << i;
    EXPECT_EQ(layer.curve().WeightAt(b.commanded_ms), b.weight) << "the key is at the commanded time";
  }
  EXPECT_EQ(layer.curve().keys().front().time_ms, 1000.0 - 40.0 - 200.0);
  EXPECT_EQ(layer.curve().keys().back().time_ms, 3000.0 - 40.0 + 200.0);
}

TEST(BeatLayerTest, AddToMovesTheStyleJointsByWeightTimesAmplitude) {
  animation::BeatStyle style = Style();
  style.joints = {{"neck_pitch", 0.05}, {"tail_wag", 0.3}, {"base_yaw", -0.02}};
  const std::vector<std::string> names = OneGesture().joint_names();
  const BeatLayer layer = BuildBeatLayer(style, {Event(1000, 1.0), Event(1400, 0.5)}, {}, 6000, names);
  ASSERT_EQ(layer.joint_names(), (std::vector<std::string>{"neck_pitch", "base_yaw"})) << "tail_wag is skipped";
  ASSERT_EQ(layer.amplitudes(), (std::vector<double>{0.05, -0.02}));
  const auto pitch = std::find(names.begin(), names.end(), "neck_pitch") - names.begin();
  const auto yaw = std::find(names.begin(), names.end(), "base_yaw") - names.begin();
  EXPECT_EQ(layer.joints(), (std::vector<int>{static_cast<int>(pitch), static_cast<int>(yaw)}));
  for (double t : {700.0, 900.0, 1000.0, 1200.0, 1400.0, 1650.0}) {
    std::vector<double> q(names.size(), 0.25);
    layer.AddTo(t, q);
    const double w = layer.curve().WeightAt(t);
    for (size_t j = 0; j < q.size(); ++j) {
      const double expected = static_cast<long>(j) == pitch ? 0.25 + w * 0.05
                              : static_cast<long>(j) == yaw ? 0.25 - w * 0.02
                                                            : 0.25;
      EXPECT_DOUBLE_EQ(q[j], expected) << names[j] << " at " << t;
    }
  }
  EXPECT_DOUBLE_EQ(layer.curve().WeightAt(1000.0), 1.0);
  // No style joint among the timeline's: no layer at all.
  style.joints = {{"tail_wag", 0.3}};
  const BeatLayer none = BuildBeatLayer(style, {Event(1000, 1.0)}, {}, 6000, names);
  EXPECT_TRUE(none.empty());
  EXPECT_TRUE(none.joints().empty());
}

// ---- in the timeline -------------------------------------------------------------------------------------------

std::vector<BeatEvent> EveryMs(double step_ms, double from_ms, double to_ms, double strength) {
  std::vector<BeatEvent> out;
  for (double t = from_ms; t <= to_ms; t += step_ms) out.push_back(Event(t, strength));
  return out;
}

const std::vector<W> kNoGestures = {{"so", 300, 600},   {"it", 700, 900},    {"goes", 1000, 1500},
                                    {"on", 1700, 2000}, {"and", 2200, 2500}, {"on", 2700, 3200}};

Timeline Gestureless(ScheduleParams params, const animation::Library& library = ShippedLibrary()) {
  params.audio_end_ms = 3600;
  return BuildTimeline(Predictions(kNoGestures), Timings(kNoGestures), Emotion::kAnger, library, params);
}

TEST(BeatLayerTimelineTest, SampleAddsTheCurveTimesAmplitudeOnTheStyleJointsOnly) {
  ScheduleParams params;
  params.idle_weight = 0.0;  // the idle layer fades under the beats (the next test); here only the curve differs
  params.beat_events = EveryMs(400, 400, 3200, 0.8);
  params.beat_lag_ms = 30;
  const Timeline on = Gestureless(params);
  params.beats = false;
  const Timeline off = Gestureless(params);
  ASSERT_TRUE(on.gestures().empty());
  const BeatLayer& layer = on.beat_layer();
  ASSERT_FALSE(layer.empty());
  EXPECT_DOUBLE_EQ(layer.lag_ms(), 30.0);
  const animation::BeatStyle& style = *ShippedLibrary().BeatStyleFor(Emotion::kAnger);
  ASSERT_EQ(layer.joint_names().size(), style.joints.size());
  double largest = 0.0;
  for (double t_ms = 0; t_ms <= 3600; t_ms += 5) {
    const TimelineSample a = on.Sample(t_ms / 1000.0), b = off.Sample(t_ms / 1000.0);
    const double w = layer.curve().WeightAt(t_ms);
    largest = std::max(largest, std::abs(w));
    for (size_t j = 0; j < on.joint_names().size(); ++j) {
      double amplitude = 0.0;
      for (const animation::BeatJoint& bj : style.joints)
        if (bj.joint == on.joint_names()[j]) amplitude = bj.amplitude;
      if (amplitude == 0.0) EXPECT_EQ(a.positions[j], b.positions[j]) << on.joint_names()[j] << " at " << t_ms;
      else EXPECT_NEAR(a.positions[j] - b.positions[j], w * amplitude, 1e-12) << on.joint_names()[j] << " at " << t_ms;
    }
  }
  EXPECT_GT(largest, 0.5) << "the layer moved";
}

// Under a run of beats the idle layer is crossfaded out as under a gesture: neck_roll, which the idle layer moves
// and anger's style does not, is home in the middle of the run and breathes without beats.
TEST(BeatLayerTimelineTest, TheIdleLayerFadesUnderARunOfBeats) {
  ScheduleParams params;
  params.beat_events = EveryMs(400, 400, 3200, 0.8);
  const Timeline on = Gestureless(params);
  params.beats = false;
  const Timeline off = Gestureless(params);
  const BeatLayer& layer = on.beat_layer();
  ASSERT_FALSE(layer.empty());
  const size_t roll = static_cast<size_t>(std::find(on.joint_names().begin(), on.joint_names().end(), "neck_roll") -
                                          on.joint_names().begin());
  ASSERT_LT(roll, on.joint_names().size());
  const double middle_ms = 0.5 * (layer.beats().front().commanded_ms + layer.beats().back().commanded_ms);
  EXPECT_DOUBLE_EQ(layer.Envelope(middle_ms, on.params().blend_ms), 1.0);
  EXPECT_EQ(on.Sample(middle_ms / 1000.0).positions[roll], 0.0);
  EXPECT_NE(off.Sample(middle_ms / 1000.0).positions[roll], 0.0);
  EXPECT_EQ(layer.Envelope(layer.beats().front().commanded_ms - 2000.0, on.params().blend_ms), 0.0);
}

TEST(BeatLayerTimelineTest, NoLayerWhenOffWithoutEventsOrWithoutAStyle) {
  ScheduleParams params;
  params.beat_events = EveryMs(400, 400, 3200, 0.8);
  params.beats = false;
  EXPECT_TRUE(Gestureless(params).beat_layer().empty());
  EXPECT_TRUE(Gestureless(params).beat_layer().joints().empty());
  EXPECT_TRUE(Gestureless(ScheduleParams{}).beat_layer().empty());
  EXPECT_TRUE(Gestureless(ScheduleParams{}).beat_layer().joints().empty());
  // The shipped library without its "beats" section.
  const std::string dir = gesture::testing::TempDir("schedule");
  const std::filesystem::path animations = std::filesystem::path(GESTURE_SOURCE_ROOT) / "animations";
  for (const auto& entry : std::filesystem::directory_iterator(animations))
    if (entry.path().extension() == ".json") std::filesystem::copy_file(entry.path(), dir / entry.path().filename());
  nlohmann::json index = nlohmann::json::parse(ReadFile(dir + "/library.json"));
  index.erase("beats");
  WriteFileAtomic(dir + "/library.json", index.dump(2));
  const animation::Library bare = animation::LoadLibrary(
      dir + "/library.json", animation::LoadRobotLimits(std::string(GESTURE_TEST_DATA) + "/animation/robot.urdf"));
  params.beats = true;
  const Timeline none = Gestureless(params, bare);
  EXPECT_TRUE(none.beat_layer().empty());
  EXPECT_TRUE(none.beat_layer().joints().empty());
  EXPECT_FALSE(Gestureless(params).beat_layer().empty()) << "the same events with the shipped styles";
  params.beats = false;
  const Timeline off = Gestureless(params);
  for (double t = 0.0; t < 3.6; t += 0.01) EXPECT_EQ(none.Sample(t).positions, off.Sample(t).positions) << t;
}

// The layer never moves the robot inside an iconic gesture's stroke search window: every sample there is the
// same with and without beats, so a beat can never be the peak the timing check measures.
TEST(BeatLayerTimelineTest, IconicGesturesAreUntouchedInsideTheirStrokeSearchWindows) {
  const std::vector<W> words = {{"we", 300, 600},
                                {"won", 2000, 2300, true, 0.9},
                                {"the", 2400, 2600},
                                {"cup", 5000, 5400, true, 0.5},
                                {"today", 5600, 6000},
                                {"again", 7000, 7600},
                                {"friends", 8200, 8800, true, 0.3}};
  for (Emotion emotion : {Emotion::kAnger, Emotion::kJoy, Emotion::kSadness, Emotion::kSurprise}) {
    ScheduleParams params{.audio_end_ms = 10000};
    params.beat_events = EveryMs(100, 100, 9900, 1.0);
    params.beat_lag_ms = 35;
    const Timeline on = BuildTimeline(Predictions(words), Timings(words), emotion, ShippedLibrary(), params);
    params.beats = false;
    const Timeline off = BuildTimeline(Predictions(words), Timings(words), emotion, ShippedLibrary(), params);
    ASSERT_GE(on.gestures().size(), 2u) << EmotionName(emotion);
    ASSERT_FALSE(on.beat_layer().empty()) << EmotionName(emotion);
    EXPECT_GT(on.beat_layer().suppressed(), 0) << EmotionName(emotion);
    for (const ScheduledGesture& g : on.gestures()) {
      for (double t = g.planned_stroke_ms - 250.0; t <= g.planned_stroke_ms + 300.0; t += 1.0)
        ASSERT_EQ(on.Sample(t / 1000.0).positions, off.Sample(t / 1000.0).positions)
            << EmotionName(emotion) << " " << g.word << " at " << t;
    }
    bool moved = false;  // and the layer does move the robot elsewhere
    for (double t = 0; t < 10000 && !moved; t += 5.0)
      moved = on.Sample(t / 1000.0).positions != off.Sample(t / 1000.0).positions;
    EXPECT_TRUE(moved) << EmotionName(emotion);
  }
}

}  // namespace
}  // namespace gesture::schedule
