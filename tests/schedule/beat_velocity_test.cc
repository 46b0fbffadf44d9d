// The beat layer never drives a joint past its velocity limit, also where it rides on an iconic gesture's
// preparation or retraction (BuildBeatLayer's too_fast rule), for every shipped style.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/emotion.h"
#include "schedule/timeline.h"
#include "test_library.h"

namespace gesture::schedule {
namespace {

using testing::Predictions;
using testing::ShippedLibrary;
using testing::Timings;
using testing::W;

// Gestures on every sixth word at high intensity and a strong beat event every 90 ms: the densest case the
// layer meets.
Timeline Dense(Emotion emotion) {
  std::vector<W> words;
  for (int i = 0; i < 24; ++i) words.push_back({"word", 300.0 + i * 300.0, 300.0 + i * 300.0 + 280.0, i % 6 == 2, 0.9});
  ScheduleParams params{.idle_weight = 0.0, .audio_end_ms = 8000.0};
  for (double t = 100.0; t < 8000.0; t += 90.0) params.beat_events.push_back({t, 1.0, "onset", -1});
  params.beat_lag_ms = 85.0;
  return BuildTimeline(Predictions(words), Timings(words), emotion, ShippedLibrary(), params);
}

TEST(BeatVelocityTest, BeatsStayBelowEveryVelocityLimit) {
  const animation::RobotLimits& robot = ShippedLibrary().robot();
  int beats = 0, checked = 0;
  for (Emotion emotion : kAllEmotions) {
    const Timeline tl = Dense(emotion);
    const BeatLayer& layer = tl.beat_layer();
    beats += static_cast<int>(layer.beats().size());
    constexpr double kStepMs = 2.0;
    TimelineSample prev = tl.Sample(0.0), now;
    std::vector<double> beat_prev(tl.joint_names().size(), 0.0), beat_now(tl.joint_names().size(), 0.0);
    for (double t = kStepMs; t < tl.audio_end_ms(); t += kStepMs) {
      tl.Sample(t / 1000.0, now);
      std::fill(beat_now.begin(), beat_now.end(), 0.0);
      layer.AddTo(t, beat_now);
      for (const int j : layer.joints()) {
        const size_t k = static_cast<size_t>(j);
        if (beat_now[k] == beat_prev[k]) continue;
        ++checked;
        const double speed = std::abs(now.positions[k] - prev.positions[k]) / (kStepMs / 1000.0);
        ASSERT_LE(speed, robot.joints[k].velocity * 1.0 + 1e-9)
            << EmotionName(emotion) << " " << tl.joint_names()[k] << " at " << t << " ms";
      }
      std::swap(prev, now);
      std::swap(beat_prev, beat_now);
    }
  }
  EXPECT_GT(beats, 8 * 3);  // every style plays beats here
  EXPECT_GT(checked, 1000);
}

// A gesture that already drives neck_pitch at 85% of its limit (a ramp) under beats whose own moves reach 19% of
// it: the beats that would add up past the limit are dropped, and the rest keep the sum below it.
TEST(BeatVelocityTest, BeatsOnAFastGestureAreDropped) {
  const animation::RobotLimits& robot = ShippedLibrary().robot();
  std::vector<std::string> names;
  for (const auto& j : robot.joints) names.push_back(j.name);
  const size_t pitch = static_cast<size_t>(std::find(names.begin(), names.end(), "neck_pitch") - names.begin());
  const double vmax = robot.joints[pitch].velocity;
  animation::BeatStyle style{.joints = {{"neck_pitch", 0.05}}, .min_spacing_ms = 300.0, .rebound = -0.5};
  std::vector<BeatEvent> events;
  for (double t = 500.0; t < 5000.0; t += 300.0) events.push_back({t, 1.0, "onset", -1});
  auto ramp = [&](double t_ms, std::vector<double>& q) { q[pitch] += 0.85 * vmax * t_ms / 1000.0; };
  BeatLayerParams params{.robot = &robot, .gesture_targets = ramp};
  const BeatLayer layer = BuildBeatLayer(style, events, {}, 6000.0, names, params);
  EXPECT_GT(layer.too_fast(), 0);
  EXPECT_FALSE(layer.beats().empty());  // beats whose moves run against the ramp stay
  std::vector<double> q(names.size()), q_prev(names.size());
  ramp(0.0, q_prev);
  for (double t = 2.0; t < 6000.0; t += 2.0) {
    std::fill(q.begin(), q.end(), 0.0);
    ramp(t, q);
    layer.AddTo(t, q);
    EXPECT_LE(std::abs(q[pitch] - q_prev[pitch]) / 0.002, vmax + 1e-9) << "at " << t << " ms";
    std::swap(q, q_prev);
  }
  // Without the robot the same beats all play, and the sum exceeds the limit.
  const BeatLayer unchecked = BuildBeatLayer(style, events, {}, 6000.0, names, {});
  EXPECT_EQ(unchecked.too_fast(), 0);
  EXPECT_GT(unchecked.beats().size(), layer.beats().size());
}

// After each dropped beat the check resumes just before the curve changed instead of from its first key: over a
// long fast gesture with many beats dropped, the gesture targets are asked about once per control step of the
// speech plus a short stretch per drop (a scan from the first key after every drop asks drops x steps).
TEST(BeatVelocityTest, DroppingManyBeatsChecksEachStepAboutOnce) {
  const animation::RobotLimits& robot = ShippedLibrary().robot();
  std::vector<std::string> names;
  for (const auto& j : robot.joints) names.push_back(j.name);
  const size_t pitch = static_cast<size_t>(std::find(names.begin(), names.end(), "neck_pitch") - names.begin());
  const double vmax = robot.joints[pitch].velocity;
  animation::BeatStyle style{.joints = {{"neck_pitch", 0.05}}, .min_spacing_ms = 300.0, .rebound = -0.5};
  std::vector<BeatEvent> events;
  for (int i = 0; i < 300; ++i) events.push_back({500.0 + 310.0 * i, 1.0, "onset", i});
  const double end_ms = 500.0 + 310.0 * 300 + 2000.0;
  long asked = 0;
  auto saw = [&](double t_ms, std::vector<double>& q) {  // up at 90% of the limit for 2 s, down for 2 s
    ++asked;
    const double phase = std::fmod(t_ms, 4000.0);
    q[pitch] += 0.9 * vmax * (phase < 2000.0 ? phase : 4000.0 - phase) / 1000.0;
  };
  const BeatLayer layer =
      BuildBeatLayer(style, events, {}, end_ms, names, {.lag_ms = 40.0, .robot = &robot, .gesture_targets = saw});
  ASSERT_GT(layer.too_fast(), 50);
  ASSERT_FALSE(layer.beats().empty());
  const double steps = end_ms / 2.0;  // 2 ms control steps
  EXPECT_LT(static_cast<double>(asked), steps + layer.too_fast() * 1000.0)
      << asked << " gesture target evaluations for " << steps << " steps and " << layer.too_fast() << " drops";
}

}  // namespace
}  // namespace gesture::schedule
