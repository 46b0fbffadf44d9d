#include "check/stroke.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gesture::check {

size_t NearestIndex(const std::vector<double>& times, double t) {
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  if (it == times.begin()) return 0;
  if (it == times.end()) return times.size() - 1;
  const size_t i = static_cast<size_t>(it - times.begin());
  return (t - times[i - 1] <= times[i] - t) ? i - 1 : i;
}

namespace {

// Vertex of the parabola through (t-1, y-1), (t0, y0), (t+1, y+1) on a uniform grid, clamped to one step.
double RefinePeak(const std::vector<double>& times, const std::vector<double>& values, size_t peak) {
  if (peak == 0 || peak + 1 >= values.size()) return times[peak];
  const double y0 = values[peak - 1], y1 = values[peak], y2 = values[peak + 1];
  const double denominator = y0 - 2.0 * y1 + y2;
  if (denominator >= 0.0) return times[peak];  // not a strict maximum
  const double offset = std::clamp(0.5 * (y0 - y2) / denominator, -0.5, 0.5);
  const double step = offset >= 0 ? times[peak + 1] - times[peak] : times[peak] - times[peak - 1];
  return times[peak] + offset * step;
}

double PeakTime(const std::vector<double>& times, const std::vector<double>& values, const StrokeWindow& window,
                bool refine) {
  size_t best = times.size();
  for (size_t i = 0; i < times.size(); ++i) {
    if (times[i] < window.begin_s - 1e-9 || times[i] > window.end_s + 1e-9) continue;
    if (best == times.size() || values[i] > values[best]) best = i;
  }
  if (best == times.size()) {
    throw Error("check.window",
                "no samples in [" + std::to_string(window.begin_s) + ", " + std::to_string(window.end_s) + "] s");
  }
  return refine ? RefinePeak(times, values, best) : times[best];
}

}  // namespace

double SimStrokeTime(const sim::Trajectory& trajectory, int joint_column, const StrokeWindow& window) {
  if (joint_column < 0 || trajectory.time_s.empty()) throw Error("check.window", "no trajectory for the stroke joint");
  const auto column = static_cast<size_t>(joint_column);
  const double reference = trajectory.position[NearestIndex(trajectory.time_s, window.reference_s)][column];
  std::vector<double> displacement(trajectory.time_s.size());
  for (size_t i = 0; i < displacement.size(); ++i) {
    const double d = trajectory.position[i][column] - reference;
    displacement[i] = window.direction == 0 ? std::abs(d) : window.direction * d;
  }
  return PeakTime(trajectory.time_s, displacement, window, /*refine=*/false);
}

double FrameStrokeTime(const std::vector<double>& frame_times_s, const std::vector<image::Image>& frames,
                       const StrokeWindow& window) {
  if (frames.empty() || frames.size() != frame_times_s.size()) throw Error("check.window", "no frames to measure");
  const image::Image& reference = frames[NearestIndex(frame_times_s, window.reference_s)];
  std::vector<double> difference(frames.size(), 0.0);
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frame_times_s[i] < window.begin_s - 0.1 || frame_times_s[i] > window.end_s + 0.1) continue;
    difference[i] = image::CompareImages(reference, frames[i]).mean_abs;
  }
  return FrameStrokeTime(frame_times_s, difference, window);
}

double FrameStrokeTime(const std::vector<double>& frame_times_s, const std::vector<double>& rest_difference,
                       const StrokeWindow& window) {
  if (rest_difference.empty() || rest_difference.size() != frame_times_s.size()) {
    throw Error("check.window", "no frames to measure");
  }
  std::vector<double> displacement(rest_difference.size(), 0.0);
  for (size_t i = 0; i < rest_difference.size(); ++i) {
    if (frame_times_s[i] < window.begin_s - 0.1 || frame_times_s[i] > window.end_s + 0.1) continue;
    displacement[i] = rest_difference[i];
  }
  return PeakTime(frame_times_s, displacement, window, /*refine=*/true);
}

}  // namespace gesture::check
