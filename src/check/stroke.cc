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

SampleRange WindowSamples(const std::vector<double>& times, const StrokeWindow& window) {
  // InWindow's bounds, as it computes them.
  const auto first = std::lower_bound(times.begin(), times.end(), window.begin_s - 1e-9);
  const auto last = std::upper_bound(first, times.end(), window.end_s + 1e-9);
  return {static_cast<size_t>(first - times.begin()), static_cast<size_t>(last - times.begin())};
}

SampleRange StrokeSamples(const std::vector<double>& times, const StrokeWindow& window) {
  const SampleRange in = WindowSamples(times, window);
  return {in.begin > 0 && in.begin < in.end ? in.begin - 1 : in.begin, in.end};
}

double StrokeInstant(const std::vector<double>& times, const std::vector<double>& value, const StrokeWindow& window) {
  const SampleRange r = StrokeSamples(times, window);
  return StrokeInstant(std::span(times).subspan(r.begin, r.end - r.begin),
                       std::span(value).subspan(r.begin, r.end - r.begin), window);
}

double StrokeInstant(std::span<const double> times, std::span<const double> value, const StrokeWindow& window) {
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
  const SampleRange r = StrokeSamples(trajectory.time_s, window);
  std::vector<double> displacement(r.end - r.begin);
  for (size_t i = 0; i < displacement.size(); ++i) {
    const double d = trajectory.position[r.begin + i][column] - reference;
    displacement[i] = InStrokeDirection(d, window.direction);
  }
  return StrokeInstant(std::span(trajectory.time_s).subspan(r.begin, displacement.size()), displacement, window);
}

double FrameStrokeTime(const std::vector<double>& frame_times_s, const std::vector<double>& value,
                       const StrokeWindow& window) {
  if (value.empty() || value.size() != frame_times_s.size()) throw Error("check.window", "no frames to measure");
  const SampleRange r = StrokeSamples(frame_times_s, window);
  std::vector<double> displacement(r.end - r.begin, 0.0);
  for (size_t i = 0; i < displacement.size(); ++i) {
    const double t = frame_times_s[r.begin + i];
    if (t < window.begin_s - 0.1 || t > window.end_s + 0.1) continue;
    displacement[i] = value[r.begin + i];
  }
  return StrokeInstant(std::span(frame_times_s).subspan(r.begin, displacement.size()), displacement, window);
}

}  // namespace gesture::check
