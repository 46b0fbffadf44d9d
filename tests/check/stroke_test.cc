#include "check/stroke.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace gesture::check {
namespace {

// The stroke is the arrival within top_share (10%) of the peak displacement from the reference: for a Gaussian
// dip of width 0.1 s, 0.1 * sqrt(ln(1 / 0.9)) s before its lowest point; with top_share 0, the lowest point.
TEST(SimStrokeTest, FindsTheArrivalAtThePeakDisplacementFromTheReference) {
  sim::Trajectory trajectory;
  trajectory.joint_names = {"a", "b"};
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * 0.002;
    trajectory.time_s.push_back(t);
    // joint b rests at 0.1 and dips to -0.2 at t = 0.8 s
    trajectory.position.push_back({0.0, 0.1 - 0.3 * std::exp(-std::pow((t - 0.8) / 0.1, 2))});
    trajectory.velocity.push_back({0.0, 0.0});
  }
  const double arrival = 0.8 - 0.1 * std::sqrt(std::log(1.0 / 0.9));
  EXPECT_NEAR(SimStrokeTime(trajectory, 1, {.reference_s = 0.2, .begin_s = 0.3, .end_s = 1.5}), arrival, 1e-4);
  EXPECT_NEAR(SimStrokeTime(trajectory, 1, {.reference_s = 0.2, .begin_s = 0.3, .end_s = 1.5, .top_share = 0.0}), 0.8,
              1e-9);
  // a window that stops early sees only the approach: it arrives near the window's end
  EXPECT_NEAR(SimStrokeTime(trajectory, 1, {.reference_s = 0.2, .begin_s = 0.3, .end_s = 0.6}), 0.6, 0.005);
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
  StrokeWindow either{.reference_s = 0.0, .begin_s = 0.2, .end_s = 0.9, .direction = 0};
  either.top_share = 0.0;  // the peaks themselves
  EXPECT_NEAR(SimStrokeTime(trajectory, 0, either), 0.3, 0.003);
  StrokeWindow up = either;
  up.direction = 1;
  EXPECT_NEAR(SimStrokeTime(trajectory, 0, up), 0.6, 0.003);
  StrokeWindow down = either;
  down.direction = -1;
  EXPECT_NEAR(SimStrokeTime(trajectory, 0, down), 0.3, 0.003);
}

// A stroke that holds its pose: the actuator creeps toward the target for a while (a larger value 0.2 s later),
// and the stroke is where it arrived, not where the creep ends.
TEST(SimStrokeTest, AHeldStrokeArrivesWhereItReachesTheHold) {
  sim::Trajectory trajectory;
  trajectory.joint_names = {"yaw"};
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * 0.002;
    const double rise = t < 0.5 ? 0.3 * std::sin(M_PI * t) : 0.3 + 1e-5 * std::min(t - 0.5, 0.2);
    trajectory.time_s.push_back(t);
    trajectory.position.push_back({rise});
    trajectory.velocity.push_back({0.0});
  }
  const StrokeWindow window{.reference_s = 0.0, .begin_s = 0.1, .end_s = 1.5, .direction = 1};
  const double arrival = std::asin(0.9) / M_PI;  // 0.3 * sin(pi t) = 0.9 * 0.3
  EXPECT_NEAR(SimStrokeTime(trajectory, 0, window), arrival, 0.002);
  StrokeWindow peak = window;
  peak.top_share = 0.0;
  EXPECT_NEAR(SimStrokeTime(trajectory, 0, peak), 0.7, 0.002);  // the end of the creep
}

// From frames, the arrival is interpolated between the two frames around the threshold.
TEST(FrameStrokeTest, InterpolatesTheArrivalBetweenFrames) {
  std::vector<double> times, value;
  const double true_peak = 0.51;  // between frames at 0.5 and 0.533
  for (int f = 0; f < 30; ++f) {
    const double t = f / 30.0;
    times.push_back(t);
    const double level = std::max(0.0, 1.0 - std::abs(t - true_peak) / 0.3);
    value.push_back(level * level);
  }
  const StrokeWindow window{.reference_s = 0.0, .begin_s = 0.2, .end_s = 0.9};
  // The sampled peak is the frame at 0.5 s (0.934); 90% of it is crossed between the frames at 0.467 and 0.5.
  const double threshold = 0.9 * value[15];
  const double expected = 0.51 - 0.3 * (1.0 - std::sqrt(threshold));
  const double measured = FrameStrokeTime(times, value, window);
  EXPECT_NEAR(measured, expected, 0.002);
  EXPECT_GT(measured, times[14]);
  EXPECT_LT(measured, times[15]);
  // Only the window counts: a larger value outside it is not the peak.
  value[3] = 10.0;
  EXPECT_NEAR(FrameStrokeTime(times, value, window), measured, 1e-12);
  EXPECT_THROW(FrameStrokeTime(times, {}, window), Error);
}

}  // namespace
}  // namespace gesture::check
