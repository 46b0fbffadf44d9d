#include "check/stroke.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace gesture::check {
namespace {

TEST(SimStrokeTest, FindsPeakDisplacementFromTheReference) {
  sim::Trajectory trajectory;
  trajectory.joint_names = {"a", "b"};
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * 0.002;
    trajectory.time_s.push_back(t);
    // joint b rests at 0.1 and dips to -0.2 at t = 0.8 s
    trajectory.position.push_back({0.0, 0.1 - 0.3 * std::exp(-std::pow((t - 0.8) / 0.1, 2))});
    trajectory.velocity.push_back({0.0, 0.0});
  }
  EXPECT_NEAR(SimStrokeTime(trajectory, 1, {.reference_s = 0.2, .begin_s = 0.3, .end_s = 1.5}), 0.8, 1e-9);
  // a window that stops early sees only the approach
  EXPECT_NEAR(SimStrokeTime(trajectory, 1, {.reference_s = 0.2, .begin_s = 0.3, .end_s = 0.6}), 0.6, 1e-9);
  EXPECT_THROW(SimStrokeTime(trajectory, 1, {.reference_s = 0, .begin_s = 5, .end_s = 6}), Error);
}

TEST(SimStrokeTest, DirectionIgnoresALargerWindUpTheOtherWay) {
  sim::Trajectory trajectory;
  trajectory.joint_names = {"neck"};
  for (int i = 0; i <= 500; ++i) {
    const double t = i * 0.002;
    // wind-up to -0.3 at 0.3 s, stroke to +0.2 at 0.6 s
    const double q = -0.3 * std::exp(-std::pow((t - 0.3) / 0.08, 2)) + 0.2 * std::exp(-std::pow((t - 0.6) / 0.08, 2));
    trajectory.time_s.push_back(t);
    trajectory.position.push_back({q});
    trajectory.velocity.push_back({0.0});
  }
  const StrokeWindow either{.reference_s = 0.0, .begin_s = 0.2, .end_s = 0.9, .direction = 0};
  EXPECT_NEAR(SimStrokeTime(trajectory, 0, either), 0.3, 0.003);
  StrokeWindow up = either;
  up.direction = 1;
  EXPECT_NEAR(SimStrokeTime(trajectory, 0, up), 0.6, 0.003);
  StrokeWindow down = either;
  down.direction = -1;
  EXPECT_NEAR(SimStrokeTime(trajectory, 0, down), 0.3, 0.003);
}

TEST(FrameStrokeTest, RefinesThePeakBetweenFrames) {
  std::vector<double> times, value;
  const double true_peak = 0.51;  // between frames at 0.5 and 0.533
  for (int f = 0; f < 30; ++f) {
    const double t = f / 30.0;
    times.push_back(t);
    const double level = std::max(0.0, 1.0 - std::abs(t - true_peak) / 0.3);
    value.push_back(level * level);
  }
  const double measured = FrameStrokeTime(times, value, {.reference_s = 0.0, .begin_s = 0.2, .end_s = 0.9});
  EXPECT_NEAR(measured, true_peak, 1.0 / 60.0);
  EXPECT_NE(measured, 0.5);  // refined, not the nearest frame
  // Only the window counts: a larger value outside it is not the peak.
  value[3] = 10.0;
  EXPECT_NEAR(FrameStrokeTime(times, value, {.reference_s = 0.0, .begin_s = 0.2, .end_s = 0.9}), measured, 1e-12);
  EXPECT_THROW(FrameStrokeTime(times, {}, {.begin_s = 0.2, .end_s = 0.9}), Error);
}

}  // namespace
}  // namespace gesture::check
