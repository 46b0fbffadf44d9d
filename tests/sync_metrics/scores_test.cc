#include "sync_metrics/scores.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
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

// The nearest partner is found by bisection over the sorted partners: the very sum a scan of every partner gives,
// for partners in any order, with repeats and a NaN (which the scan's std::min never picks).
TEST(ScoresTest, MeanGaussianMatchEqualsTheScanOfEveryPartner) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> time(0.0, 60.0);
  for (int round = 0; round < 20; ++round) {
    std::vector<double> from(300), to(200);
    for (double& t : from) t = time(rng);
    for (double& t : to) t = time(rng);  // unsorted
    to[5] = to[6];
    to[7] = std::nan("");
    from[0] = to[9];  // a distance of exactly 0
    double sum = 0.0;
    for (double a : from) {
      double best = INFINITY;
      for (double b : to) best = std::min(best, std::abs(a - b));
      sum += std::exp(-best * best / (2.0 * 0.3 * 0.3));
    }
    EXPECT_EQ(*MeanGaussianMatch(from, to, 0.3), sum / static_cast<double>(from.size())) << round;
  }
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

// The chance level's draws are pinned by hand: std::mt19937_64 seeded 5489 (its default seed) first returns
// 14514284786278117030 (the standard's value), so one onset over 1 s lies at (x >> 11) / 2^53 = 0.7868210 s;
// seeded 5490 it returns 17464546435846986912, 0.9467550 s. Against one beat at 0 s with sigma 1 s the match is
// exp(-t^2 / 2): 0.7337818 and 0.6387945.
TEST(ScoresTest, ChanceDrawsAreTheRawGeneratorOutputMappedByHand) {
  SyncParams one{.bc_sigma_s = 1.0, .beat_align_sigma_s = 1.0, .control_shuffles = 1};
  ChanceScores c = ChanceSyncScores(1, 1.0, {{0.0}}, {0.0}, one);
  ASSERT_TRUE(c.beat_consistency.has_value());
  ASSERT_TRUE(c.beat_align.has_value());
  EXPECT_NEAR(*c.beat_consistency, 0.7337818, 1e-7);
  EXPECT_NEAR(*c.beat_align, 0.7337818, 1e-7);
  // Draw k is seeded control_seed + k: two draws are the mean of the two above.
  SyncParams two = one;
  two.control_shuffles = 2;
  EXPECT_NEAR(*ChanceSyncScores(1, 1.0, {{0.0}}, {0.0}, two).beat_align, (0.7337818 + 0.6387945) / 2, 1e-7);
  SyncParams shifted = one;
  shifted.control_seed = 5490;
  EXPECT_NEAR(*ChanceSyncScores(1, 1.0, {{0.0}}, {0.0}, shifted).beat_align, 0.6387945, 1e-7);
  // The draw scales with the duration: 0.7868210 * 2 s = 1.5736419 s; exp(-1.5736419^2 / 2) = 0.2899130.
  EXPECT_NEAR(*ChanceSyncScores(1, 2.0, {{0.0}}, {0.0}, one).beat_align, 0.2899130, 1e-7);
}

TEST(ScoresTest, ChanceIsDeterministicAndAScore) {
  const std::vector<std::vector<double>> joints = {{0.4, 1.1, 1.9, 2.6, 3.3}, {0.8, 2.2, 3.7}};
  const std::vector<double> kinetic = {0.4, 0.8, 1.1, 1.9, 2.2, 2.6, 3.3, 3.7};
  const ChanceScores a = ChanceSyncScores(12, 4.0, joints, kinetic);
  const ChanceScores b = ChanceSyncScores(12, 4.0, joints, kinetic);
  ASSERT_TRUE(a.beat_consistency.has_value());
  ASSERT_TRUE(a.beat_align.has_value());
  EXPECT_EQ(*a.beat_consistency, *b.beat_consistency);  // bit for bit
  EXPECT_EQ(*a.beat_align, *b.beat_align);
  for (double v : {*a.beat_consistency, *a.beat_align}) {
    EXPECT_GT(v, 0.0);
    EXPECT_LT(v, 1.0);
  }
  // Another seed draws other onsets.
  SyncParams other;
  other.control_seed = 77;
  EXPECT_NE(*ChanceSyncScores(12, 4.0, joints, kinetic, other).beat_align, *a.beat_align);
}

TEST(ScoresTest, ChanceOfAMotionOnTheOnsetsIsClearlyBelowItsScore) {
  // Ten onsets over 10 s and a motion with a beat exactly on each: BeatAlign 1, BC 1. By chance, a motion beat
  // has a random onset within 0.05 s (BeatAlign's sigma) with probability about 1 - (1 - 0.1 / 10)^10 = 0.1.
  std::vector<double> onsets;
  for (int i = 0; i < 10; ++i) onsets.push_back(0.5 + i);
  EXPECT_DOUBLE_EQ(*BeatAlign(onsets, onsets), 1.0);
  EXPECT_DOUBLE_EQ(*BeatConsistency(onsets, {onsets}), 1.0);
  const ChanceScores c = ChanceSyncScores(10, 10.0, {onsets}, onsets);
  EXPECT_LT(*c.beat_align, 0.3);
  EXPECT_LT(*c.beat_consistency, 0.8);
}

TEST(ScoresTest, ChanceAgainstAMotionThatAlwaysHasABeatIsOne) {
  // A beat every 10 ms: every random onset is within 5 ms of one, exp(-0.005^2 / 0.18) > 0.9998 (BC).
  std::vector<double> dense;
  for (int i = 0; i <= 400; ++i) dense.push_back(i * 0.01);
  EXPECT_GT(*ChanceSyncScores(30, 4.0, {dense}, {}).beat_consistency, 0.9998);
  // A joint without beats scores 0 in BC, a motion without beats 0 in BeatAlign, by chance as for real.
  const ChanceScores none = ChanceSyncScores(30, 4.0, {{}}, {});
  EXPECT_DOUBLE_EQ(*none.beat_consistency, 0.0);
  EXPECT_DOUBLE_EQ(*none.beat_align, 0.0);
}

TEST(ScoresTest, ChanceIsUndefinedExactlyWhenTheScoreIs) {
  const ChanceScores no_onsets = ChanceSyncScores(0, 4.0, {{1.0}}, {1.0});
  EXPECT_FALSE(no_onsets.beat_consistency.has_value());
  EXPECT_FALSE(no_onsets.beat_align.has_value());
  const ChanceScores no_joints = ChanceSyncScores(5, 4.0, {}, {});
  EXPECT_FALSE(no_joints.beat_consistency.has_value());  // as BeatConsistency(onsets, {})
  EXPECT_TRUE(no_joints.beat_align.has_value());         // as BeatAlign(onsets, {}) = 0
}

TEST(ScoresTest, BadChanceParamsAreErrors) {
  SyncParams zero;
  zero.control_shuffles = 0;
  try {
    ChanceSyncScores(5, 4.0, {{1.0}}, {1.0}, zero);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "sync.params");
    EXPECT_EQ(e.where().field, "control_shuffles");
    EXPECT_EQ(e.message(), "expected at least 1 shuffle, got 0");
  }
  EXPECT_THROW(ChanceSyncScores(-1, 4.0, {}, {}), Error);
  EXPECT_THROW(ChanceSyncScores(5, -1.0, {}, {}), Error);
  EXPECT_THROW(ChanceSyncScores(5, INFINITY, {}, {}), Error);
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
  // The chance level: the same motion beats against 3 random onsets over the audio's 4 s (one joint's beats
  // are not exposed, so BC's control is only bounded). By chance a motion beat rarely meets an onset.
  ASSERT_TRUE(r.beat_align_control.has_value());
  EXPECT_EQ(*r.beat_align_control, *ChanceSyncScores(3, 4.0, {}, r.kinetic_beats_s).beat_align);
  EXPECT_LT(*r.beat_align_control, *r.beat_align - 0.2);
  ASSERT_TRUE(r.beat_consistency_control.has_value());
  EXPECT_GE(*r.beat_consistency_control, 0.0);
  EXPECT_LT(*r.beat_consistency_control, *r.beat_consistency);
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
  EXPECT_FALSE(r.beat_consistency_control.has_value());
  EXPECT_FALSE(r.beat_align_control.has_value());
  EXPECT_GT(r.bc_motion_beats, 0);
}

TEST(ScoresTest, ZeroShufflesIsAnErrorOnEveryInput) {
  const Scene s = MakeScene({}, 0.0);  // silent: no onsets, no control drawn, still refused
  SyncParams p;
  p.control_shuffles = 0;
  try {
    ComputeSyncScores(s.audio, 22050, s.names, s.times, s.positions, p);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "sync.params");
  }
}

}  // namespace
}  // namespace gesture::sync
