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

bool InWindow(double t, const StrokeWindow& w) { return t >= w.begin_s - 1e-9 && t <= w.end_s + 1e-9; }

}  // namespace

double StrokeInstant(const std::vector<double>& times, const std::vector<double>& value, const StrokeWindow& window) {
  size_t best = times.size();
  for (size_t i = 0; i < times.size(); ++i) {
    if (!InWindow(times[i], window)) continue;
    if (best == times.size() || value[i] > value[best]) best = i;
  }
  if (best == times.size()) {
    throw Error("check.window",
                "no samples in [" + std::to_string(window.begin_s) + ", " + std::to_string(window.end_s) + "] s");
  }
  const double peak = value[best];
  if (!(peak > 0.0) || !(window.top_share > 0.0)) return times[best];
  const double threshold = peak * (1.0 - window.top_share);
  size_t arrival = best;
  while (arrival > 0 && InWindow(times[arrival - 1], window) && value[arrival - 1] >= threshold) --arrival;
  if (arrival == 0 || value[arrival - 1] >= threshold) return times[arrival];
  const double before = value[arrival - 1], at = value[arrival];
  const double t = times[arrival - 1] + (threshold - before) / (at - before) * (times[arrival] - times[arrival - 1]);
  return std::clamp(t, window.begin_s, times[arrival]);
}

double SimStrokeTime(const sim::Trajectory& trajectory, int joint_column, const StrokeWindow& window) {
  if (joint_column < 0 || trajectory.time_s.empty()) throw Error("check.window", "no trajectory for the stroke joint");
  const auto column = static_cast<size_t>(joint_column);
  const double reference = trajectory.position[NearestIndex(trajectory.time_s, window.reference_s)][column];
  std::vector<double> displacement(trajectory.time_s.size());
  for (size_t i = 0; i < displacement.size(); ++i) {
    const double d = trajectory.position[i][column] - reference;
    displacement[i] = InStrokeDirection(d, window.direction);
  }
  return StrokeInstant(trajectory.time_s, displacement, window);
}

double FrameStrokeTime(const std::vector<double>& frame_times_s, const std::vector<double>& value,
                       const StrokeWindow& window) {
  if (value.empty() || value.size() != frame_times_s.size()) throw Error("check.window", "no frames to measure");
  std::vector<double> displacement(value.size(), 0.0);
  for (size_t i = 0; i < value.size(); ++i) {
    if (frame_times_s[i] < window.begin_s - 0.1 || frame_times_s[i] > window.end_s + 0.1) continue;
    displacement[i] = value[i];
  }
  return StrokeInstant(frame_times_s, displacement, window);
}

}  // namespace gesture::check
