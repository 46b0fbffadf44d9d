#include "animation/validate.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

namespace gesture::animation {
namespace {

using nlohmann::json;

const std::string kFixture = std::string(GESTURE_TEST_DATA) + "/animation/robot.urdf";

// A one-track clip on `joint` through the given (time, value, interpolation) keys.
Clip OneTrack(const std::string& name, const std::string& joint, const json& keys, double duration = 1.0) {
  json doc = {{"format", "gesture-clip/1"},
              {"name", name},
              {"duration_s", duration},
              {"stroke_joint", joint},
              {"sync", {{"start", 0}, {"ready", 0}, {"stroke", 0}, {"relax", 0}, {"end", duration}}},
              {"tracks", json::array({{{"joint", joint}, {"keys", keys}}})},
              {"metadata", json::object()}};
  // put the stroke at the peak so only the tested issue shows
  double peak_t = 0, peak = -1;
  for (const auto& k : keys)
    if (std::abs(k["value"].get<double>()) > peak) peak = std::abs(k["value"].get<double>()), peak_t = k["time_s"];
  doc["sync"]["stroke"] = doc["sync"]["relax"] = peak_t;
  doc["sync"]["ready"] = 0;
  return ParseClip(doc, "animations/" + name + ".json");
}

json K(double t, double v, const char* interp = "linear") {
  return {{"time_s", t}, {"value", v}, {"interpolation", interp}};
}

std::vector<std::string> Messages(const Clip& clip) {
  std::vector<std::string> out;
  for (const auto& e : ValidateClip(clip, LoadRobotLimits(kFixture))) out.push_back(e.what());
  return out;
}

TEST(ValidateTest, GoodClipHasNoIssues) {
  Clip clip = OneTrack("ok", "neck_pitch", json::array({K(0, 0, "cubic"), K(0.5, 0.5, "cubic"), K(1.0, 0)}));
  EXPECT_TRUE(Messages(clip).empty());
}

TEST(ValidateTest, PositionLimitMessageIsPinned) {
  Clip clip = OneTrack("joy_high", "neck_pitch",
                       json::array({K(0, 0), K(0.3, 0.2), K(0.6, 0.4), K(1.0, 0.9), K(1.6, 0.0)}), 2.0);
  auto m = Messages(clip);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m[0],
            "[gesture.clip.position_limit] animations/joy_high.json: clip 'joy_high' track 'neck_pitch' key 3: "
            "value 0.9 exceeds upper limit 0.6 rad");
  Clip low = OneTrack("low", "neck_roll", json::array({K(0, 0), K(0.5, -0.35), K(1.0, 0)}));
  EXPECT_EQ(Messages(low).at(0),
            "[gesture.clip.position_limit] animations/low.json: clip 'low' track 'neck_roll' key 1: "
            "value -0.35 is below lower limit -0.3 rad");
}

TEST(ValidateTest, VelocityLimitMessageIsPinned) {
  // 0 -> 0.5 rad in 0.1 s is 5 rad/s; neck_pitch allows 2.5.
  Clip clip = OneTrack("fast", "neck_pitch", json::array({K(0, 0), K(0.1, 0.5), K(0.5, 0)}));
  auto m = Messages(clip);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0],
            "[gesture.clip.velocity_limit] animations/fast.json: clip 'fast' track 'neck_pitch' keys 0-1: "
            "speed 5 rad/s at 0 s exceeds velocity limit 2.5 rad/s");
}

TEST(ValidateTest, VelocityComesFromTheInterpolatedCurve) {
  // Cubic 0 -> 0.5 rad in 0.25 s: the keys' average speed is 2 rad/s (allowed) but the curve peaks at
  // 1.5 x 2 = 3 rad/s in the middle of the segment.
  Clip clip =
      OneTrack("smooth", "neck_pitch", json::array({K(0, 0, "cubic"), K(0.25, 0.5, "cubic"), K(1.0, 0, "cubic")}));
  auto m = Messages(clip);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0],
            "[gesture.clip.velocity_limit] animations/smooth.json: clip 'smooth' track 'neck_pitch' keys 0-1: "
            "speed 3 rad/s at 0.125 s exceeds velocity limit 2.5 rad/s");
  // The same keys with linear interpolation are within the limit.
  EXPECT_TRUE(Messages(OneTrack("lin", "neck_pitch", json::array({K(0, 0), K(0.25, 0.5), K(1.0, 0)}))).empty());
}

TEST(ValidateTest, PrismaticEyeStrokeUsesMetres) {
  Clip clip = OneTrack("eyes", "left_eye_stroke", json::array({K(0, 0), K(0.05, 0.012), K(0.5, 0)}));
  EXPECT_EQ(Messages(clip).at(0),
            "[gesture.clip.velocity_limit] animations/eyes.json: clip 'eyes' track 'left_eye_stroke' keys 0-1: "
            "speed 0.24 m/s at 0 s exceeds velocity limit 0.15 m/s");
}

TEST(ValidateTest, StepJumpsAreInstantaneous) {
  Clip clip = OneTrack("jump", "neck_pitch", json::array({K(0, 0, "step"), K(0.5, 0.2), K(1.0, 0)}));
  EXPECT_EQ(Messages(clip).at(0),
            "[gesture.clip.velocity_limit] animations/jump.json: clip 'jump' track 'neck_pitch' keys 0-1: "
            "step of 0.2 rad at 0.5 s is an instantaneous jump (velocity limit 2.5 rad/s); use linear or cubic");
}

TEST(ValidateTest, UnknownJointHomeAndStroke) {
  auto m = Messages(OneTrack("nose", "nose_wiggle", json::array({K(0, 0), K(1.0, 0)})));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].rfind("[gesture.clip.unknown_joint] animations/nose.json: clip 'nose' track 'nose_wiggle': joint "
                       "'nose_wiggle' is not a movable joint of robot 'haru_fixture' (base_yaw, ",
                       0),
            0u)
      << m[0];
  m = Messages(OneTrack("away", "neck_pitch", json::array({K(0, 0), K(1.0, 0.2)})));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0],
            "[gesture.clip.not_home] animations/away.json: clip 'away' track 'neck_pitch': a one-shot clip must "
            "start and end at the home pose 0 (first value 0, last value 0.2)");
  json doc = ClipToJson(OneTrack("late", "neck_pitch", json::array({K(0, 0), K(0.5, 0.3), K(1.0, 0)})));
  doc["sync"]["stroke"] = 0.2;
  doc["sync"]["ready"] = 0.1;
  auto issues = ValidateClip(ParseClip(doc, "late.json"), LoadRobotLimits(kFixture));
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_STREQ(issues[0].what(),
               "[gesture.clip.stroke_mismatch] late.json: clip 'late' sync.stroke: sync.stroke 0.2 s is not at the "
               "peak displacement of 'neck_pitch' (0.5 s; tolerance 0.02 s)");
}

// With "amplitude" the clip is also checked at its largest scale (at_bin_max): position and velocity limits.
Clip WithAmplitude(const Clip& clip, double at_bin_min, double at_bin_max) {
  json doc = ClipToJson(clip);
  doc["amplitude"] = {{"at_bin_min", at_bin_min}, {"at_bin_max", at_bin_max}};
  return ParseClip(doc, clip.source());
}

TEST(ValidateTest, LargestAmplitudeScaleMustStayWithinPositionLimits) {
  // 0.5 rad neck pitch: fine as written, x1.1 = 0.55 fine, x1.3 = 0.65 beyond the 0.6 limit.
  const Clip clip = OneTrack("tall", "neck_pitch", json::array({K(0, 0), K(0.5, 0.5), K(1.0, 0)}));
  EXPECT_TRUE(Messages(WithAmplitude(clip, 0.9, 1.1)).empty());
  const auto m = Messages(WithAmplitude(clip, 0.9, 1.3));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0],
            "[gesture.clip.position_limit] animations/tall.json: clip 'tall' track 'neck_pitch' key 1 at "
            "amplitude.at_bin_max: value 0.65 (0.5 x 1.3) exceeds upper limit 0.6 rad");
  // Scales below 1 only shrink the motion: nothing more to check.
  EXPECT_TRUE(Messages(WithAmplitude(clip, 0.5, 0.8)).empty());
}

TEST(ValidateTest, LargestAmplitudeScaleMustStayWithinVelocityLimits) {
  // 0 -> 0.4 rad in 0.2 s linear is 2 rad/s: x1.2 = 2.4 passes, x1.3 = 2.6 exceeds 2.5 (positions stay < 0.6).
  const Clip clip = OneTrack("quick", "neck_pitch", json::array({K(0, 0), K(0.2, 0.4), K(1.0, 0)}));
  EXPECT_TRUE(Messages(WithAmplitude(clip, 1.0, 1.2)).empty());
  const auto m = Messages(WithAmplitude(clip, 1.0, 1.3));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0],
            "[gesture.clip.velocity_limit] animations/quick.json: clip 'quick' track 'neck_pitch' keys 0-1 at "
            "amplitude.at_bin_max: speed 2.6 (2 x 1.3) rad/s at 0 s exceeds velocity limit 2.5 rad/s");
  // An issue of the clip as written is reported once, not again at the larger scale.
  const Clip fast = OneTrack("fast", "neck_pitch", json::array({K(0, 0), K(0.1, 0.5), K(0.5, 0)}));
  EXPECT_EQ(Messages(WithAmplitude(fast, 1.0, 1.1)).size(), 1u);
}

TEST(ValidateTest, RequireValidThrowsTheFirstIssue) {
  Clip clip = OneTrack("fast", "neck_pitch", json::array({K(0, 0), K(0.1, 0.5), K(0.5, 0)}));
  try {
    RequireValid(clip, LoadRobotLimits(kFixture));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "clip.velocity_limit");
    EXPECT_EQ(e.where().file, "animations/fast.json");
  }
}

}  // namespace
}  // namespace gesture::animation
