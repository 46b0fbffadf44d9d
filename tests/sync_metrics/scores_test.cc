#include "sync_metrics/scores.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.h"

namespace gesture::sync {
namespace {

// Hand values (exp(-d^2 / (2 sigma^2))):
//   sigma 0.3:  d 0.1 -> exp(-0.01 / 0.18) = 0.9459595;  d 0.9 -> exp(-4.5) = 0.0111090;  d 0.5 -> 0.2493522
//   sigma 0.05: d 0 -> 1;  d 0.05 -> exp(-0.5) = 0.6065307;  d 0.5 -> exp(-50) = 1.9e-22
TEST(ScoresTest, MeanGaussianMatchByHand) {
  // from 1.0: nearest 1.1 (d 0.1); from 2.0: nearest 3.0 or 1.1 -> 0.9. Mean (0.9459595 + 0.0111090) / 2.
  EXPECT_NEAR(*MeanGaussianMatch({1.0, 2.0}, {1.1, 3.0}, 0.3), 0.4785342, 1e-6);
  // Every entry without a partner scores 0; no entries: undefined.
  EXPECT_DOUBLE_EQ(*MeanGaussianMatch({1.0, 2.0}, {}, 0.3), 0.0);
  EXPECT_FALSE(MeanGaussianMatch({}, {1.0}, 0.3).has_value());
  EXPECT_DOUBLE_EQ(*MeanGaussianMatch({0.7}, {0.7}, 0.3), 1.0);
}

TEST(ScoresTest, BeatConsistencyAveragesOverOnsetsThenJoints) {
  // Joint 1 as above (0.4785342); joint 2 has no beats (0). BC = 0.4785342 / 2 = 0.2392671.
  EXPECT_NEAR(*BeatConsistency({1.0, 2.0}, {{1.1, 3.0}, {}}), 0.2392671, 1e-6);
  // Averaged over the onsets: extra motion beats far from every onset cost nothing.
  EXPECT_NEAR(*BeatConsistency({1.0, 2.0}, {{1.1, 3.0, 9.0, 12.0}}), 0.4785342, 1e-6);
  EXPECT_FALSE(BeatConsistency({}, {{1.0}}).has_value());
  EXPECT_FALSE(BeatConsistency({1.0}, {}).has_value());
}

TEST(ScoresTest, BeatAlignAveragesOverMotionBeats) {
  // Motion beats 1.0 (d 0), 1.05 (d 0.05), 1.5 (d 0.5) against audio {1.0, 2.0}, sigma 0.05:
  // (1 + 0.6065307 + 1.9e-22) / 3 = 0.5355102.
  EXPECT_NEAR(*BeatAlign({1.0, 2.0}, {1.0, 1.05, 1.5}), 0.5355102, 1e-6);
  // Averaged over the motion beats: an audio beat without a motion beat costs nothing.
  EXPECT_NEAR(*BeatAlign({1.0, 2.0, 7.0}, {1.0, 1.05, 1.5}), 0.5355102, 1e-6);
  EXPECT_DOUBLE_EQ(*BeatAlign({1.0}, {}), 0.0);  // AIST++: no motion beats scores 0
  EXPECT_FALSE(BeatAlign({}, {1.0}).has_value());
}

TEST(ScoresTest, BadSigmaIsAnError) {
  try {
    MeanGaussianMatch({1.0}, {1.0}, 0.0);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "sync.params");
  }
  EXPECT_THROW(BeatAlign({1.0}, {1.0}, -1.0), Error);
}

// Clicks and a joint that turns at given times, simulated at 500 Hz like the physics trajectory.
struct Scene {
  std::vector<float> audio;
  std::vector<std::string> names = {"nod", "still"};
  std::vector<double> times;
  std::vector<std::vector<double>> positions;
};

Scene MakeScene(const std::vector<double>& clicks_s, double turn_phase_s) {
  Scene s;
  const int rate = 22050;
  s.audio.assign(4 * rate, 0.0f);
  for (double t : clicks_s) s.audio[static_cast<size_t>(std::lround(t * rate))] = 0.8f;
  // q = sin(pi (t - phase)) turns at phase + 0.5 + k s; "still" never moves and must be left out.
  for (int i = 0; i <= 2000; ++i) {
    const double t = i * 0.002;
    s.times.push_back(t);
    s.positions.push_back({0.3 * std::sin(M_PI * (t - turn_phase_s)), 0.1});
  }
  return s;
}

TEST(ScoresTest, AlignedClicksAndTurnsScoreHigh) {
  // Clicks at 0.5, 1.5, 2.5 s; the joint turns 6 ms later (0.506, 1.506, 2.506, 3.506 s; off the frame grids,
  // so the sampled speeds have no ties). Each onset is within one hop (23 ms) after its click, each per-joint
  // beat within half a 30 fps frame (17 ms) of its turn: BC terms >= exp(-0.04^2 / 0.18) = 0.991. BeatAlign: the
  // 3.5 s motion beat has no onset within 1 s (term 0); the others are within one hop + one 60 fps frame
  // (40 ms) of an onset, term >= exp(-0.04^2 / 0.005) = 0.73, so BA is in [3 * 0.73 / 4, 3 / 4] = [0.54, 0.75].
  const Scene s = MakeScene({0.5, 1.5, 2.5}, 0.006);
  const SyncScores r = ComputeSyncScores(s.audio, 22050, s.names, s.times, s.positions);
  EXPECT_EQ(r.joints, (std::vector<std::string>{"nod"}));
  EXPECT_EQ(r.audio_onsets_s.size(), 3u);
  ASSERT_TRUE(r.beat_consistency.has_value());
  EXPECT_GE(*r.beat_consistency, 0.99);
  ASSERT_TRUE(r.beat_align.has_value());
  EXPECT_GE(*r.beat_align, 0.54);
  EXPECT_LE(*r.beat_align, 0.75);
  EXPECT_EQ(r.kinetic_beats_s.size(), 4u);
}

TEST(ScoresTest, TurnsBetweenClicksScoreLow) {
  // The joint turns at 1.006, 2.006, 3.006 s, about half a second from every click: each BC term is about
  // exp(-0.5^2 / 0.18) = 0.249 (distances 0.47..0.53 s with the onsets' lateness: 0.21..0.29).
  const Scene s = MakeScene({0.5, 1.5, 2.5}, 0.506);
  const SyncScores r = ComputeSyncScores(s.audio, 22050, s.names, s.times, s.positions);
  ASSERT_TRUE(r.beat_consistency.has_value());
  EXPECT_NEAR(*r.beat_consistency, 0.249, 0.04);
  EXPECT_FALSE(r.kinetic_beats_s.empty());
  EXPECT_LT(*r.beat_align, 1e-6);  // exp(-0.47^2 / 0.005) = exp(-44)
}

TEST(ScoresTest, SilentAudioLeavesBothUndefined) {
  Scene s = MakeScene({}, 0.0);
  const SyncScores r = ComputeSyncScores(s.audio, 22050, s.names, s.times, s.positions);
  EXPECT_TRUE(r.audio_onsets_s.empty());
  EXPECT_FALSE(r.beat_consistency.has_value());
  EXPECT_FALSE(r.beat_align.has_value());
  EXPECT_GT(r.bc_motion_beats, 0);
}

}  // namespace
}  // namespace gesture::sync
