// Beat styles: the beat curve (quintic between keys, zero outside), the runs BuildBeatCurve makes, and
// ValidateBeatStyle's rules with the fields they name; the shipped library's styles pass them.
#include "animation/beat_style.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "animation/library.h"
#include "core/emotion.h"

namespace gesture::animation {
namespace {

const std::string kFixture = std::string(GESTURE_TEST_DATA) + "/animation/robot.urdf";
const std::string kShippedIndex = std::string(GESTURE_SOURCE_ROOT) + "/animations/library.json";
const std::string kShippedRobot = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/haru.urdf";

BeatStyle Nod() {
  BeatStyle s;
  s.joints = {{"neck_pitch", 0.05}};
  s.min_spacing_ms = 300;
  s.min_strength = 0.3;
  s.rebound = -0.5;
  s.min_scale = 0.6;
  s.settle_ms = 250;
  s.max_gap_ms = 900;
  return s;
}

bool SameKeys(const std::vector<BeatKey>& a, const std::vector<BeatKey>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].time_ms != b[i].time_ms || std::abs(a[i].weight - b[i].weight) > 1e-12) return false;
  return true;
}

std::string Keys(const std::vector<BeatKey>& keys) {
  std::string out;
  for (const BeatKey& k : keys) {
    out += '(';
    out += std::to_string(k.time_ms);
    out += ", ";
    out += std::to_string(k.weight);
    out += ") ";
  }
  return out;
}

// ---- the curve ---------------------------------------------------------------------------------------------

const BeatCurve kCurve({{1000, 0.0}, {1250, 1.0}, {1550, -0.5}, {1900, 0.8}, {2150, 0.0}});

TEST(BeatCurveTest, ZeroOutsideItsKeys) {
  EXPECT_EQ(BeatCurve().WeightAt(500.0), 0.0);
  EXPECT_TRUE(BeatCurve().keys().empty());
  for (double t : {-100.0, 0.0, 999.9, 1000.0, 2150.0, 2150.1, 1e6}) EXPECT_EQ(kCurve.WeightAt(t), 0.0) << t;
  EXPECT_NE(kCurve.WeightAt(1000.5), 0.0) << "it moves right after its first key";
}

TEST(BeatCurveTest, PassesThroughEveryKeyExactly) {
  for (const BeatKey& k : kCurve.keys()) EXPECT_EQ(kCurve.WeightAt(k.time_ms), k.weight) << k.time_ms;
}

// The quintic's speed is 0 at each key (the motion turns there) and 1.875 x the mean speed half-way.
TEST(BeatCurveTest, SpeedIsZeroAtTheKeysAndPeaksHalfWay) {
  const double h = 0.01;  // ms
  auto speed = [&](double t) { return (kCurve.WeightAt(t + h) - kCurve.WeightAt(t - h)) / (2 * h); };
  const auto& keys = kCurve.keys();
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    const double span = keys[i + 1].time_ms - keys[i].time_ms;
    const double peak = 1.875 * (keys[i + 1].weight - keys[i].weight) / span;
    EXPECT_NEAR(speed(keys[i].time_ms + h), 0.0, 1e-6 * std::abs(peak)) << "leaving key " << i;
    EXPECT_NEAR(speed(keys[i + 1].time_ms - h), 0.0, 1e-6 * std::abs(peak)) << "arriving at key " << i + 1;
    EXPECT_NEAR(speed(keys[i].time_ms + span / 2), peak, 1e-6 * std::abs(peak)) << "half-way after key " << i;
  }
  for (size_t i = 1; i + 1 < keys.size(); ++i) EXPECT_NEAR(speed(keys[i].time_ms), 0.0, 1e-6) << "at key " << i;
}

TEST(BeatCurveTest, MonotoneBetweenKeys) {
  const auto& keys = kCurve.keys();
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    const double direction = keys[i + 1].weight > keys[i].weight ? 1.0 : -1.0;
    double previous = keys[i].weight;
    for (double t = keys[i].time_ms + 0.5; t <= keys[i + 1].time_ms; t += 0.5) {
      const double w = kCurve.WeightAt(t);
      EXPECT_GE(direction * (w - previous), -1e-15) << "segment " << i << " at " << t;
      EXPECT_LE(std::abs(w), std::max(std::abs(keys[i].weight), std::abs(keys[i + 1].weight)) + 1e-15) << t;
      previous = w;
    }
  }
}

// ---- runs ----------------------------------------------------------------------------------------------------

TEST(BeatCurveTest, BeatWeightScalesByStrengthAndAlternatesByRebound) {
  const BeatStyle s = Nod();
  EXPECT_DOUBLE_EQ(BeatWeight(s, 0, 0.0), 0.6);
  EXPECT_DOUBLE_EQ(BeatWeight(s, 0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(BeatWeight(s, 0, 0.5), 0.8);
  EXPECT_DOUBLE_EQ(BeatWeight(s, 1, 0.5), -0.5 * 0.8);
  EXPECT_DOUBLE_EQ(BeatWeight(s, 2, 0.5), 0.8);
  EXPECT_DOUBLE_EQ(BeatWeight(s, 3, 1.0), -0.5);
  EXPECT_DOUBLE_EQ(BeatWeight(s, 0, 2.0), 1.0) << "the strength is clamped to 0..1";
  EXPECT_DOUBLE_EQ(BeatWeight(s, 0, -1.0), 0.6);
}

// Beats closer than max_gap_ms form one run (home, down, rebound, down, ..., home); a longer gap goes home in
// between and the next run starts with a down beat again.
TEST(BeatCurveTest, RunsGoHomeSettleMsAroundAndAlternateInside) {
  const BeatStyle s = Nod();
  const BeatCurve curve = BuildBeatCurve(s, {{.time_ms = 1000, .strength = 1.0},
                                             {.time_ms = 1400, .strength = 0.5},
                                             {.time_ms = 2300, .strength = 0.0},
                                             {.time_ms = 3201, .strength = 1.0},
                                             {.time_ms = 3600, .strength = 0.5}});
  const std::vector<BeatKey> expected = {{750, 0.0},  {1000, 1.0}, {1400, -0.4}, {2300, 0.6}, {2550, 0.0},
                                         {2951, 0.0}, {3201, 1.0}, {3600, -0.4}, {3850, 0.0}};
  EXPECT_TRUE(SameKeys(curve.keys(), expected)) << Keys(curve.keys());
  EXPECT_EQ(curve.WeightAt(2700.0), 0.0) << "home between the runs";
  EXPECT_TRUE(BuildBeatCurve(s, {}).keys().empty());
  const BeatCurve one = BuildBeatCurve(s, {{.time_ms = 500, .strength = 0.5}});
  EXPECT_TRUE(SameKeys(one.keys(), {{250, 0.0}, {500, 0.8}, {750, 0.0}})) << Keys(one.keys());
}

TEST(BeatCurveTest, NewRunGoesHomeEvenWhenClose) {
  const BeatStyle s = Nod();
  const std::vector<BeatInstant> beats = {{.time_ms = 1000, .strength = 1.0}, {.time_ms = 1700, .strength = 1.0}};
  const BeatCurve joined = BuildBeatCurve(s, beats);
  EXPECT_TRUE(SameKeys(joined.keys(), {{750, 0.0}, {1000, 1.0}, {1700, -0.5}, {1950, 0.0}})) << Keys(joined.keys());
  std::vector<BeatInstant> split = beats;
  split[1].new_run = true;
  const BeatCurve curve = BuildBeatCurve(s, split);
  EXPECT_TRUE(SameKeys(curve.keys(), {{750, 0.0}, {1000, 1.0}, {1250, 0.0}, {1450, 0.0}, {1700, 1.0}, {1950, 0.0}}))
      << Keys(curve.keys());
  for (double t = 1250; t <= 1450; t += 1) EXPECT_EQ(curve.WeightAt(t), 0.0) << t;
  EXPECT_NE(joined.WeightAt(1350), 0.0);
}

// ---- validation ----------------------------------------------------------------------------------------------

RobotLimits Fixture() { return LoadRobotLimits(kFixture); }

// "field: message" of each issue.
std::vector<std::string> Issues(const BeatStyle& style, const RobotLimits& robot = Fixture()) {
  std::vector<std::string> out;
  for (const Error& e : ValidateBeatStyle(style, robot, "lib.json", "beats.joy")) {
    EXPECT_EQ(e.id(), "library.beats");
    EXPECT_EQ(e.where().file, "lib.json");
    out.push_back(e.where().field + ": " + e.message());
  }
  return out;
}

using Strings = std::vector<std::string>;

TEST(ValidateBeatStyleTest, ANodIsValid) { EXPECT_EQ(Issues(Nod()), Strings{}); }

TEST(ValidateBeatStyleTest, ParametersOutOfRangeNameTheirField) {
  auto with = [](auto change) {
    BeatStyle s = Nod();
    change(s);
    return Issues(s);
  };
  EXPECT_EQ(with([](BeatStyle& s) { s.joints.clear(); }),
            Strings{"beats.joy.joints: expected at least one joint -> amplitude"});
  EXPECT_EQ(with([](BeatStyle& s) { s.min_spacing_ms = 99; }),
            Strings{"beats.joy.min_spacing_ms: expected 100..5000 ms, got 99"});
  EXPECT_EQ(with([](BeatStyle& s) { s.min_spacing_ms = 5001, s.max_gap_ms = 6000; }),
            Strings{"beats.joy.min_spacing_ms: expected 100..5000 ms, got 5001"});
  EXPECT_EQ(with([](BeatStyle& s) { s.min_strength = 1.5; }),
            Strings{"beats.joy.min_strength: expected 0..1, got 1.5"});
  EXPECT_EQ(with([](BeatStyle& s) { s.min_strength = -0.1; }),
            Strings{"beats.joy.min_strength: expected 0..1, got -0.1"});
  EXPECT_EQ(with([](BeatStyle& s) { s.rebound = -1.2; }),
            Strings{"beats.joy.rebound: expected -1..1 (a share of a down beat), got -1.2"});
  EXPECT_EQ(with([](BeatStyle& s) { s.min_scale = 1.1; }), Strings{"beats.joy.min_scale: expected 0..1, got 1.1"});
  EXPECT_EQ(with([](BeatStyle& s) { s.settle_ms = 99; }),
            Strings{"beats.joy.settle_ms: expected 100..2000 ms, got 99"});
  EXPECT_EQ(with([](BeatStyle& s) { s.settle_ms = 2001, s.max_gap_ms = 5000; }),
            Strings{"beats.joy.settle_ms: expected 100..2000 ms, got 2001"});
  const std::string gap =
      "beats.joy.max_gap_ms: expected at least 2 x settle_ms and min_spacing_ms (and at most "
      "10000 ms), got ";
  EXPECT_EQ(with([](BeatStyle& s) { s.max_gap_ms = 499; }), Strings{gap + "499"}) << "below 2 x settle_ms (500)";
  EXPECT_EQ(with([](BeatStyle& s) { s.min_spacing_ms = 800, s.max_gap_ms = 700; }), Strings{gap + "700"})
      << "below min_spacing_ms";
  EXPECT_EQ(with([](BeatStyle& s) { s.max_gap_ms = 10001; }), Strings{gap + "10001"});
  EXPECT_EQ(with([](BeatStyle& s) { s.max_gap_ms = 500, s.min_spacing_ms = 500; }), Strings{}) << "both bounds hold";
  EXPECT_EQ(with([](BeatStyle& s) { s.rebound = std::nan(""); }).size(), 1u) << "NaN is out of every range";
  // Every parameter is reported; the joints are checked only once they are all in range.
  EXPECT_EQ(with([](BeatStyle& s) { s.min_strength = 2, s.min_scale = 2, s.joints = {{"tail", 0.1}}; }).size(), 2u);
}

TEST(ValidateBeatStyleTest, JointsMustBeMovableNonZeroAndInsideTheirRange) {
  auto joints = [](std::vector<BeatJoint> j) {
    BeatStyle s = Nod();
    s.min_spacing_ms = 1500;  // slow enough for any amplitude in range
    s.settle_ms = 800;
    s.max_gap_ms = 2000;
    s.joints = std::move(j);
    return Issues(s);
  };
  EXPECT_EQ(joints({{"tail_wag", 0.05}}),
            Strings{"beats.joy.joints.tail_wag: joint 'tail_wag' is not a movable joint of robot 'haru_fixture'"});
  EXPECT_EQ(joints({{"neck_pitch", 0.0}}),
            Strings{"beats.joy.joints.neck_pitch: expected a non-zero amplitude in rad"});
  EXPECT_EQ(joints({{"left_eye_stroke", std::nan("")}}),
            Strings{"beats.joy.joints.left_eye_stroke: expected a non-zero amplitude in m"});
  EXPECT_EQ(joints({{"neck_roll", -0.31}}),
            Strings{"beats.joy.joints.neck_roll: a beat moves neck_roll to -0.31 rad, outside [-0.3, 0.3]"});
  // Each joint on its own: the good one passes, the bad one is named.
  EXPECT_EQ(joints({{"neck_pitch", 0.05}, {"head_spin", 0.05}}),
            Strings{"beats.joy.joints.head_spin: joint 'head_spin' is not a movable joint of robot 'haru_fixture'"});
}

// A joint whose range is not symmetric about home: the rebound can leave it when the down beat does not.
TEST(ValidateBeatStyleTest, TheReboundMustStayInsideTheRangeToo) {
  const RobotLimits robot = ParseRobotLimits(R"(<?xml version="1.0"?>
<robot name="lopsided">
  <link name="base"/><link name="head"/><link name="hat"/>
  <joint name="nod" type="revolute">
    <parent link="base"/><child link="head"/><axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.6" velocity="2.5" effort="1"/>
  </joint>
  <joint name="hat_mount" type="fixed"><parent link="head"/><child link="hat"/></joint>
</robot>)",
                                             "lopsided.urdf");
  BeatStyle s = Nod();
  s.joints = {{"nod", 0.3}};
  s.rebound = -0.3;
  s.min_spacing_ms = 800;  // slow enough for 0.3 rad
  s.settle_ms = 500;
  s.max_gap_ms = 1200;
  EXPECT_EQ(Issues(s, robot), Strings{});
  s.rebound = -0.5;
  EXPECT_EQ(Issues(s, robot), Strings{"beats.joy.joints.nod: a beat moves nod to -0.15 rad, outside [-0.1, 0.6]"});
  s.rebound = 0.5;
  s.joints = {{"hat_mount", 0.1}};
  EXPECT_EQ(Issues(s, robot),
            Strings{"beats.joy.joints.hat_mount: joint 'hat_mount' is not a movable joint of robot 'lopsided'"})
      << "a fixed joint cannot move";
}

// neck_pitch's velocity limit is 2.5 rad/s; beats may use half of it. A down beat to its rebound over
// min_spacing_ms moves (1 - rebound) x amplitude, home to the first beat over settle_ms moves the amplitude,
// each at 1.875 x the mean speed at its fastest.
TEST(ValidateBeatStyleTest, MovesAtMinSpacingOrSettleMustStayUnderHalfTheVelocityLimit) {
  BeatStyle s = Nod();
  s.joints = {{"neck_pitch", 0.2}};
  s.rebound = -1.0;
  s.min_spacing_ms = 500;  // 1.875 x 0.4 rad / 0.5 s = 1.5 rad/s
  s.settle_ms = 400;       // 1.875 x 0.2 rad / 0.4 s = 0.94 rad/s
  EXPECT_EQ(Issues(s), Strings{"beats.joy.joints.neck_pitch: a beat-to-beat move at min_spacing_ms (500 ms) drives "
                               "neck_pitch at 1.5 rad/s, above 1.25 rad/s (50% of its velocity limit)"});
  s.min_spacing_ms = 700;  // 1.07 rad/s
  EXPECT_EQ(Issues(s), Strings{});
  s.settle_ms = 250;  // 1.5 rad/s
  EXPECT_EQ(Issues(s), Strings{"beats.joy.joints.neck_pitch: the move from home at settle_ms (250 ms) drives "
                               "neck_pitch at 1.5 rad/s, above 1.25 rad/s (50% of its velocity limit)"});
  // The share of the limit is a parameter.
  EXPECT_TRUE(ValidateBeatStyle(s, Fixture(), "lib.json", "beats.joy", 0.7).empty());
  // A slide's speed is in m/s.
  s.joints = {{"left_eye_stroke", 0.01}};
  s.rebound = -0.5;
  s.settle_ms = 120;  // 1.875 x 0.01 m / 0.12 s = 0.156 m/s, above 0.075
  EXPECT_EQ(Issues(s), Strings{"beats.joy.joints.left_eye_stroke: the move from home at settle_ms (120 ms) drives "
                               "left_eye_stroke at 0.156 m/s, above 0.075 m/s (50% of its velocity limit)"});
}

TEST(ValidateBeatStyleTest, TheShippedLibrarysEightStylesPass) {
  for (const std::string& urdf : {kFixture, kShippedRobot}) {
    const RobotLimits robot = LoadRobotLimits(urdf);
    const Library library = LoadLibrary(kShippedIndex, robot);
    for (Emotion e : kAllEmotions) {
      const BeatStyle* style = library.BeatStyleFor(e);
      ASSERT_NE(style, nullptr) << EmotionName(e);
      EXPECT_FALSE(style->joints.empty()) << EmotionName(e);
      EXPECT_TRUE(ValidateBeatStyle(*style, robot, kShippedIndex, "beats." + std::string(EmotionName(e))).empty())
          << EmotionName(e) << " against " << urdf;
    }
  }
}

}  // namespace
}  // namespace gesture::animation
