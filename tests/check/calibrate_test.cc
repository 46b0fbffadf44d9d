#include "check/calibrate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/emotion.h"
#include "core/error.h"

namespace gesture::check {
namespace {

const std::string kRoot = GESTURE_SOURCE_ROOT;

// Every shipped clip peaks after its commanded stroke (position actuators lag), by less than the longest clip
// lead the scheduler can afford; the fast joy/neutral nods lag less than the slow sadness droops. The arrival
// (within 10% of the peak, what the scheduler calibrates) comes earlier than the peak, before the commanded
// stroke for a clip that eases into it.
TEST(CalibrateTest, ShippedClipsLagTheirCommandedStroke) {
  const sim::SimModel model = sim::SimModel::Load(kRoot + "/robots/haru/scene.xml");
  const animation::Library library = animation::LoadLibrary(
      kRoot + "/animations/library.json", animation::LoadRobotLimits(kRoot + "/robots/haru/haru.urdf"));
  const auto peak = CalibrateStrokeLag(model, library, {.top_share = 0.0});
  EXPECT_EQ(peak.size(), library.all_clips().size() - 1);  // all but idle
  for (const auto& [clip, ms] : peak) {
    EXPECT_GT(ms, 20.0) << clip;
    EXPECT_LT(ms, 800.0) << clip;
  }
  EXPECT_LT(peak.at("joy_high"), peak.at("sadness_low"));
  const auto arrival = CalibrateStrokeLag(model, library);
  for (const auto& [clip, ms] : arrival) {
    EXPECT_LT(ms, peak.at(clip)) << clip;
    EXPECT_GT(ms, -250.0) << clip;  // within the scheduler's search window before the stroke
  }
}

TEST(CalibrateTest, ClipForAnotherRobotIsAnError) {
  const sim::SimModel model = sim::SimModel::Load(std::string(GESTURE_TEST_DATA) + "/sim/two_joint.xml");
  const animation::Clip clip = animation::ParseClipText(
      R"({"format": "gesture-clip/1", "name": "bad", "duration_s": 1.0, "stroke_joint": "elbow",
          "sync": {"start": 0, "ready": 0.2, "stroke": 0.5, "relax": 0.7, "end": 1.0},
          "tracks": [{"joint": "elbow", "keys": [{"time_s": 0, "value": 0}, {"time_s": 0.5, "value": 0.5},
                                                  {"time_s": 1.0, "value": 0}]}],
          "metadata": {"emotion": "joy", "intensity_bin": "high"}})",
      "bad.json");
  try {
    MeasureClipStrokeLag(model, clip);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "sim.unknown_joint");
  }
}

TEST(CalibrateTest, SlowHingeLagsMoreThanAStiffOne) {
  const sim::SimModel model = sim::SimModel::Load(std::string(GESTURE_TEST_DATA) + "/sim/two_joint.xml");
  auto nod = [](const std::string& joint, double peak) {
    return animation::ParseClipText(
        R"({"format": "gesture-clip/1", "name": "nod", "duration_s": 1.0, "stroke_joint": ")" + joint + R"(",
            "sync": {"start": 0, "ready": 0.2, "stroke": 0.5, "relax": 0.7, "end": 1.0},
            "tracks": [{"joint": ")" +
            joint + R"(", "keys": [{"time_s": 0, "value": 0, "interpolation": "cubic"},
                {"time_s": 0.5, "value": )" +
            std::to_string(peak) + R"(, "interpolation": "cubic"},
                {"time_s": 1.0, "value": 0}]}],
            "metadata": {"emotion": "joy", "intensity_bin": "high"}})",
        "nod.json");
  };
  const double hinge_lag = MeasureClipStrokeLag(model, nod("hinge", 0.5));    // kp 2 on a 0.2 kg arm: slow
  const double slide_lag = MeasureClipStrokeLag(model, nod("slide", 0.015));  // kp 100 on 0.05 kg: stiff
  EXPECT_GT(hinge_lag, slide_lag);
  // Its peak lags the commanded one; its arrival within 10% of it comes before (the cubic eases in).
  EXPECT_GE(MeasureClipStrokeLag(model, nod("slide", 0.015), {.top_share = 0.0}), 0.0);
  EXPECT_LT(slide_lag, 0.0);
}

// The shipped anger style's beats, played alone on Haru: its motion turns later than commanded (the position
// actuators' lag), the same on every run and however many beats are played (the run's first and last, which
// leave and reach home, do not count).
TEST(CalibrateTest, BeatLagOfTheShippedAngerStyle) {
  const sim::SimModel model = sim::SimModel::Load(kRoot + "/robots/haru/scene.xml");
  const animation::Library library = animation::LoadLibrary(
      kRoot + "/animations/library.json", animation::LoadRobotLimits(kRoot + "/robots/haru/haru.urdf"));
  const animation::BeatStyle* anger = library.BeatStyleFor(Emotion::kAnger);
  ASSERT_NE(anger, nullptr);
  const double lag = MeasureBeatLag(model, *anger);
  EXPECT_GT(lag, 20.0);
  EXPECT_LT(lag, 200.0);
  EXPECT_EQ(MeasureBeatLag(model, *anger), lag) << "deterministic";
  for (int beats : {3, 12})
    EXPECT_NEAR(MeasureBeatLag(model, *anger, {.beats = beats}), lag, 1e-6) << beats << " beats";
}

TEST(CalibrateTest, BeatLagFollowsTheActuatorAndNamesAnUnknownJoint) {
  const sim::SimModel model = sim::SimModel::Load(std::string(GESTURE_TEST_DATA) + "/sim/two_joint.xml");
  animation::BeatStyle style;
  style.min_spacing_ms = 500;
  style.settle_ms = 300;
  style.max_gap_ms = 900;
  style.joints = {{"hinge", 0.2}};  // kp 2 on a 0.2 kg arm: slow
  const double hinge = MeasureBeatLag(model, style);
  style.joints = {{"slide", 0.01}};  // kp 100 on 0.05 kg: stiff
  const double slide = MeasureBeatLag(model, style);
  EXPECT_GT(hinge, slide);
  EXPECT_LT(std::abs(slide), 2.0) << "the stiff slide turns within a simulation step (2 ms) of its key";
  style.joints = {{"elbow", 0.1}};
  try {
    MeasureBeatLag(model, style);
    FAIL() << "elbow is not a joint of the model";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "sim.unknown_joint");
  }
}

}  // namespace
}  // namespace gesture::check
