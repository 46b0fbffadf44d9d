#include "sync_metrics/motion_beats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.h"

namespace gesture::sync {
namespace {

// One channel q(t) at `fps` for frames 0 .. duration * fps.
template <typename F>
MotionSeries Sampled(double fps, double duration_s, F q) {
  MotionSeries m;
  m.fps = fps;
  m.names = {"j"};
  for (int k = 0; k <= static_cast<int>(std::lround(duration_s * fps)); ++k) m.frames.push_back({q(k / fps)});
  return m;
}

std::vector<double> Times(const std::vector<int>& frames, double fps) {
  std::vector<double> t;
  for (int f : frames) t.push_back(f / fps);
  return t;
}

TEST(MotionBeatsTest, StrictLocalMinimaLikeArgrelextrema) {
  // order 1: index 2 (1 < 2 and 1 < 2); 5 and 6 tie with each other, so neither is strictly lower.
  EXPECT_EQ(StrictLocalMinima({3, 2, 1, 2, 3, 2, 2, 3}, 1), (std::vector<int>{2}));
  // The ends compare with themselves (mode "clip") and are never minima.
  EXPECT_TRUE(StrictLocalMinima({0, 1, 2}, 1).empty());
  EXPECT_TRUE(StrictLocalMinima({2, 1, 0}, 1).empty());
  // order 2: index 2 has 1 two frames away, index 4 is below all four neighbours.
  EXPECT_EQ(StrictLocalMinima({5, 4, 3, 4, 1, 4, 5}, 2), (std::vector<int>{4}));
  // order 2 near the end: index 5 compares with 6, 6 (clipped), 4, 3.
  EXPECT_EQ(StrictLocalMinima({9, 9, 9, 9, 8, 7, 8}, 2), (std::vector<int>{5}));
  EXPECT_THROW(StrictLocalMinima({1, 0, 1}, 0), Error);
}

TEST(MotionBeatsTest, JointSpeedsAreCentralDifferences) {
  MotionSeries m{.fps = 10.0, .names = {"a"}, .frames = {{0.0}, {1.0}, {3.0}, {3.0}}};
  const auto s = JointSpeeds(m);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_DOUBLE_EQ(s[0][0], 10.0);  // (1 - 0) * 10 (forward)
  EXPECT_DOUBLE_EQ(s[1][0], 15.0);  // (3 - 0) / 0.2
  EXPECT_DOUBLE_EQ(s[2][0], 10.0);  // (3 - 1) / 0.2
  EXPECT_DOUBLE_EQ(s[3][0], 0.0);   // (3 - 3) * 10 (backward)
}

// q = sin(pi t) at 30 fps for 4 s: it turns at t = 0.5, 1.5, 2.5, 3.5 s (frames 15, 45, 75, 105), where the
// central difference is exactly 0 (the samples either side are symmetric about the turning point).
TEST(MotionBeatsTest, SineTurningPointsAreBeats) {
  const MotionSeries m = Sampled(30.0, 4.0, [](double t) { return std::sin(M_PI * t); });
  const auto beats = PerJointMotionBeats(m);
  ASSERT_EQ(beats.size(), 1u);
  const std::vector<double> expected = Times({15, 45, 75, 105}, 30.0);
  ASSERT_EQ(beats[0].size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(beats[0][i], expected[i], 1e-12);
}

TEST(MotionBeatsTest, ThresholdAtTheMinimumDropsFullStops) {
  // EMAGE's rule as written: speed at the minimum must exceed 0.3 of the mean. A reversal stops (speed 0).
  const MotionSeries m = Sampled(30.0, 4.0, [](double t) { return std::sin(M_PI * t); });
  PerJointBeatParams at_min;
  at_min.threshold_at = ThresholdAt::kMinimum;
  EXPECT_TRUE(PerJointMotionBeats(m, at_min)[0].empty());
}

// q = t - 0.5 sin(2 pi t) / (2 pi): speed 1 - 0.5 cos(2 pi t) never stops; it slows to 0.5 (half its mean
// speed of 1) at t = 1, 2, 3 s (frames 30, 60, 90; 0 s and 4 s are the ends).
TEST(MotionBeatsTest, SlowdownsWithoutStopping) {
  const MotionSeries m = Sampled(30.0, 4.0, [](double t) { return t - 0.5 * std::sin(2 * M_PI * t) / (2 * M_PI); });
  const std::vector<double> expected = Times({30, 60, 90}, 30.0);
  for (ThresholdAt at : {ThresholdAt::kMinimum, ThresholdAt::kWindow}) {
    PerJointBeatParams p;
    p.threshold_at = at;
    const auto beats = PerJointMotionBeats(m, p)[0];
    ASSERT_EQ(beats.size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(beats[i], expected[i], 1e-12);
  }
  // Normalized speed at the minima is about 0.5: a threshold of 0.6 at the minimum removes them, while the
  // window (peak about 1.5) keeps them.
  PerJointBeatParams high;
  high.speed_threshold = 0.6;
  high.threshold_at = ThresholdAt::kMinimum;
  EXPECT_TRUE(PerJointMotionBeats(m, high)[0].empty());
  high.threshold_at = ThresholdAt::kWindow;
  EXPECT_EQ(PerJointMotionBeats(m, high)[0].size(), 3u);
}

TEST(MotionBeatsTest, StillJointHasNoBeats) {
  const MotionSeries m = Sampled(30.0, 2.0, [](double) { return 0.25; });
  EXPECT_TRUE(PerJointMotionBeats(m)[0].empty());
}

TEST(MotionBeatsTest, KineticEnvelopeSumsAbsoluteDisplacements) {
  MotionSeries m{.fps = 60.0, .names = {"a", "b"}, .frames = {{0, 0}, {1, -2}, {1.5, -2}}};
  EXPECT_EQ(KineticEnvelope(m), (std::vector<double>{0.0, 3.0, 0.5}));
}

// sin(pi (t - 1/120)) at 60 fps turns at 0.5 + 1/120 s, halfway between frames 30 and 31, so the backward
// difference at frame 31 is exactly 0: beats at frames 31, 91, 151, 211. A still second channel adds nothing.
TEST(MotionBeatsTest, EnvelopeBeatsOfASine) {
  MotionSeries m = Sampled(60.0, 4.0, [](double t) { return std::sin(M_PI * (t - 1.0 / 120.0)); });
  m.names.push_back("still");
  for (auto& row : m.frames) row.push_back(0.7);
  const std::vector<double> beats = EnvelopeMotionBeats(m);
  const std::vector<double> expected = Times({31, 91, 151, 211}, 60.0);
  ASSERT_EQ(beats.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(beats[i], expected[i], 1e-12);
}

TEST(MotionBeatsTest, ResampleInterpolatesLinearly) {
  const MotionSeries m = ResampleAtFps({"a"}, {0.0, 0.1, 0.2}, {{0.0}, {1.0}, {3.0}}, 20.0);
  ASSERT_EQ(m.frames.size(), 5u);  // 0, 0.05, 0.1, 0.15, 0.2 s
  const double expected[] = {0.0, 0.5, 1.0, 2.0, 3.0};
  for (size_t k = 0; k < 5; ++k) EXPECT_NEAR(m.frames[k][0], expected[k], 1e-12) << k;
  EXPECT_DOUBLE_EQ(m.FrameTime(3), 0.15);
}

TEST(MotionBeatsTest, ResampleRejectsBadInput) {
  try {
    ResampleAtFps({"a", "b"}, {0.0, 0.1}, {{0.0, 1.0}, {1.0}}, 30.0);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "sync.input");
    EXPECT_EQ(e.where().field, "position[1]");
  }
  EXPECT_THROW(ResampleAtFps({"a"}, {0.1, 0.0}, {{0.0}, {1.0}}, 30.0), Error);
  EXPECT_THROW(ResampleAtFps({"a"}, {}, {}, 30.0), Error);
  EXPECT_THROW(ResampleAtFps({"a"}, {0.0}, {{0.0}}, 0.0), Error);
}

TEST(MotionBeatsTest, MovingChannelsKeepsJointsWithEnoughRange) {
  MotionSeries m{.fps = 30.0, .names = {"a", "b", "c"}, .frames = {{0, 1, 0}, {0.005, 1, 0.5}, {0.002, 1, 0.2}}};
  const MotionSeries moving = MovingChannels(m, 0.01);
  EXPECT_EQ(moving.names, (std::vector<std::string>{"c"}));
  ASSERT_EQ(moving.frames.size(), 3u);
  EXPECT_EQ(moving.frames[1], (std::vector<double>{0.5}));
}

}  // namespace
}  // namespace gesture::sync
