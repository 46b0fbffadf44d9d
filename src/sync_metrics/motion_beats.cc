#include "sync_metrics/motion_beats.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/format.h"

namespace gesture::sync {
namespace {

void CheckRate(double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw Error("sync.params", "expected a frame rate > 0, got " + FormatNumber(fps), {.field = "fps"});
  }
}

void CheckOrder(int order) {
  if (order < 1)
    throw Error("sync.params", "expected order >= 1 frame, got " + std::to_string(order), {.field = "order"});
}

}  // namespace

MotionSeries ResampleAtFps(const std::vector<std::string>& names, const std::vector<double>& times_s,
                           const std::vector<std::vector<double>>& positions, double fps) {
  CheckRate(fps);
  if (times_s.empty()) throw Error("sync.input", "the trajectory has no samples", {.field = "time_s"});
  if (positions.size() != times_s.size()) {
    throw Error("sync.input",
                "the trajectory has " + std::to_string(times_s.size()) + " times but " +
                    std::to_string(positions.size()) + " position rows",
                {.field = "position"});
  }
  for (size_t i = 0; i < times_s.size(); ++i) {
    if (positions[i].size() != names.size()) {
      throw Error(
          "sync.input",
          "expected " + std::to_string(names.size()) + " joint positions, got " + std::to_string(positions[i].size()),
          {.field = "position[" + std::to_string(i) + "]"});
    }
    if (!std::isfinite(times_s[i]) || (i > 0 && times_s[i] < times_s[i - 1])) {
      throw Error("sync.input", "sample times must be finite and increasing",
                  {.field = "time_s[" + std::to_string(i) + "]"});
    }
  }
  MotionSeries out;
  out.fps = fps;
  out.names = names;
  const int last = static_cast<int>(std::floor(times_s.back() * fps + 1e-9));
  size_t j = 0;  // times_s[j] <= t < times_s[j + 1]
  for (int k = 0; k <= std::max(0, last); ++k) {
    const double t = k / fps;
    while (j + 1 < times_s.size() && times_s[j + 1] <= t) ++j;
    std::vector<double> row = positions[j];
    if (j + 1 < times_s.size() && t > times_s[j]) {
      const double span = times_s[j + 1] - times_s[j];
      const double a = span > 0.0 ? (t - times_s[j]) / span : 0.0;
      for (size_t c = 0; c < row.size(); ++c) row[c] += a * (positions[j + 1][c] - positions[j][c]);
    }
    out.frames.push_back(std::move(row));
  }
  return out;
}

MotionSeries MovingChannels(const MotionSeries& series, double min_range) {
  MotionSeries out;
  out.fps = series.fps;
  std::vector<size_t> keep;
  for (size_t c = 0; c < series.names.size(); ++c) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& row : series.frames) {
      lo = std::min(lo, row[c]);
      hi = std::max(hi, row[c]);
    }
    if (!series.frames.empty() && hi - lo >= min_range) keep.push_back(c);
  }
  for (size_t c : keep) out.names.push_back(series.names[c]);
  for (const auto& row : series.frames) {
    std::vector<double> r;
    r.reserve(keep.size());
    for (size_t c : keep) r.push_back(row[c]);
    out.frames.push_back(std::move(r));
  }
  return out;
}

std::vector<int> StrictLocalMinima(const std::vector<double>& v, int order) {
  CheckOrder(order);
  const int n = static_cast<int>(v.size());
  std::vector<int> minima;
  for (int i = 0; i < n; ++i) {
    bool is_min = true;
    for (int k = 1; k <= order && is_min; ++k) {
      const double plus = v[static_cast<size_t>(std::min(n - 1, i + k))];
      const double minus = v[static_cast<size_t>(std::max(0, i - k))];
      is_min = v[i] < plus && v[i] < minus;
    }
    if (is_min) minima.push_back(i);
  }
  return minima;
}

std::vector<std::vector<double>> JointSpeeds(const MotionSeries& series) {
  CheckRate(series.fps);
  const size_t n = series.frames.size(), channels = series.names.size();
  std::vector<std::vector<double>> speed(n, std::vector<double>(channels, 0.0));
  if (n < 2) return speed;
  for (size_t k = 0; k < n; ++k) {
    const size_t a = k == 0 ? 0 : k - 1;
    const size_t b = k + 1 == n ? n - 1 : k + 1;
    const double dt = static_cast<double>(b - a) / series.fps;
    for (size_t c = 0; c < channels; ++c) speed[k][c] = std::abs(series.frames[b][c] - series.frames[a][c]) / dt;
  }
  return speed;
}

std::vector<std::vector<double>> PerJointMotionBeats(const MotionSeries& series, const PerJointBeatParams& params) {
  CheckRate(series.fps);
  CheckOrder(params.order);
  const std::vector<std::vector<double>> speed = JointSpeeds(series);
  const size_t n = speed.size();
  std::vector<std::vector<double>> beats(series.names.size());
  for (size_t c = 0; c < series.names.size(); ++c) {
    std::vector<double> v(n);
    double sum = 0.0;
    for (size_t k = 0; k < n; ++k) sum += v[k] = speed[k][c];
    if (!(sum > 0.0)) continue;  // never moves: no beats
    const double mean = sum / static_cast<double>(n);
    for (double& s : v) s /= mean;
    for (int k : StrictLocalMinima(v, params.order)) {
      double tested = v[static_cast<size_t>(k)];
      if (params.threshold_at == ThresholdAt::kWindow) {
        const int lo = std::max(0, k - params.order), hi = std::min(static_cast<int>(n) - 1, k + params.order);
        tested = *std::max_element(v.begin() + lo, v.begin() + hi + 1);
      }
      if (tested > params.speed_threshold) beats[c].push_back(series.FrameTime(k));
    }
  }
  return beats;
}

std::vector<double> KineticEnvelope(const MotionSeries& series) {
  std::vector<double> env(series.frames.size(), 0.0);
  for (size_t k = 1; k < series.frames.size(); ++k) {
    double sum = 0.0;
    for (size_t c = 0; c < series.names.size(); ++c) sum += std::abs(series.frames[k][c] - series.frames[k - 1][c]);
    env[k] = sum;
  }
  return env;
}

std::vector<double> EnvelopeMotionBeats(const MotionSeries& series, const EnvelopeBeatParams& params) {
  CheckRate(series.fps);
  CheckOrder(params.order);
  std::vector<double> beats;
  for (int k : StrictLocalMinima(KineticEnvelope(series), params.order)) beats.push_back(series.FrameTime(k));
  return beats;
}

}  // namespace gesture::sync
