#include "animation/beat_style.h"

#include <algorithm>

#include "core/format.h"

namespace gesture::animation {

namespace {

// Minimum jerk from 0 to 1: position, speed and acceleration 0 at both ends.
double Quintic(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

}  // namespace

std::vector<Error> ValidateBeatStyle(const BeatStyle& style, const RobotLimits& robot, const std::string& file,
                                     const std::string& field, double velocity_fraction) {
  std::vector<Error> issues;
  auto add = [&](const std::string& f, const std::string& message) {
    issues.emplace_back("library.beats", message, Location{.file = file, .field = field + "." + f});
  };
  if (style.joints.empty()) add("joints", "expected at least one joint -> amplitude");
  if (!(style.min_spacing_ms >= 100.0 && style.min_spacing_ms <= 5000.0))
    add("min_spacing_ms", "expected 100..5000 ms, got " + FormatNumber(style.min_spacing_ms, 6));
  if (!(style.min_strength >= 0.0 && style.min_strength <= 1.0))
    add("min_strength", "expected 0..1, got " + FormatNumber(style.min_strength, 6));
  if (!(style.rebound >= -1.0 && style.rebound <= 1.0))
    add("rebound", "expected -1..1 (a share of a down beat), got " + FormatNumber(style.rebound, 6));
  if (!(style.min_scale >= 0.0 && style.min_scale <= 1.0))
    add("min_scale", "expected 0..1, got " + FormatNumber(style.min_scale, 6));
  if (!(style.settle_ms >= 100.0 && style.settle_ms <= 2000.0))
    add("settle_ms", "expected 100..2000 ms, got " + FormatNumber(style.settle_ms, 6));
  if (!(style.max_gap_ms >= 2.0 * style.settle_ms && style.max_gap_ms >= style.min_spacing_ms &&
        style.max_gap_ms <= 10000.0))
    add("max_gap_ms", "expected at least 2 x settle_ms and min_spacing_ms (and at most 10000 ms), got " +
                          FormatNumber(style.max_gap_ms, 6));
  if (!issues.empty()) return issues;
  for (const BeatJoint& b : style.joints) {
    const std::string f = "joints." + b.joint;
    const JointLimit* limit = robot.Find(b.joint);
    if (!limit) {
      add(f, "joint '" + b.joint + "' is not a movable joint of robot '" + robot.name + "'");
      continue;
    }
    if (!(std::isfinite(b.amplitude) && b.amplitude != 0.0)) {
      add(f, "expected a non-zero amplitude in " + std::string(limit->Unit()));
      continue;
    }
    // Both a down beat and its rebound must stay inside the joint's range around home.
    for (double w : {1.0, style.rebound}) {
      const double v = w * b.amplitude;
      if (v < limit->lower || v > limit->upper) {
        add(f, "a beat moves " + b.joint + " to " + FormatNumber(v, 4) + " " + limit->Unit() + ", outside [" +
                   FormatNumber(limit->lower, 4) + ", " + FormatNumber(limit->upper, 4) + "]");
        break;
      }
    }
    const double vmax = limit->velocity * velocity_fraction;
    const double beat_speed = BeatStyle::PeakSpeed((1.0 - style.rebound) * b.amplitude, style.min_spacing_ms);
    const double settle_speed = BeatStyle::PeakSpeed(b.amplitude, style.settle_ms);
    const std::pair<double, std::string> moves[] = {
        {beat_speed, "a beat-to-beat move at min_spacing_ms (" + FormatNumber(style.min_spacing_ms, 6) + " ms)"},
        {settle_speed, "the move from home at settle_ms (" + FormatNumber(style.settle_ms, 6) + " ms)"}};
    for (const auto& [speed, what] : moves) {
      if (speed > vmax)
        add(f, what + " drives " + b.joint + " at " + FormatNumber(speed, 3) + " " + limit->VelocityUnit() +
                   ", above " + FormatNumber(vmax, 3) + " " + limit->VelocityUnit() + " (" +
                   FormatNumber(velocity_fraction * 100.0, 3) + "% of its velocity limit)");
    }
  }
  return issues;
}

double BeatCurve::WeightAt(double time_ms) const {
  if (keys_.empty() || time_ms <= keys_.front().time_ms || time_ms >= keys_.back().time_ms) return 0.0;
  const auto next =
      std::upper_bound(keys_.begin(), keys_.end(), time_ms, [](double t, const BeatKey& k) { return t < k.time_ms; });
  const BeatKey& b = *next;
  const BeatKey& a = *(next - 1);
  const double span = b.time_ms - a.time_ms;
  if (span <= 0.0) return b.weight;
  return a.weight + (b.weight - a.weight) * Quintic((time_ms - a.time_ms) / span);
}

double BeatWeight(const BeatStyle& style, int index_in_run, double strength) {
  const double scale = style.min_scale + (1.0 - style.min_scale) * std::clamp(strength, 0.0, 1.0);
  return index_in_run % 2 == 0 ? scale : style.rebound * scale;
}

BeatCurve BuildBeatCurve(const BeatStyle& style, const std::vector<BeatInstant>& beats) {
  BeatCurve curve;
  std::vector<BeatKey>& keys = curve.keys_;
  auto end_run = [&](const BeatInstant& last) {
    keys.push_back({last.time_ms + style.settle_ms, 0.0});
    curve.runs_.back().to_ms = keys.back().time_ms;
  };
  int in_run = 0;
  for (size_t i = 0; i < beats.size(); ++i) {
    const bool starts_run = i == 0 || beats[i].new_run || beats[i].time_ms - beats[i - 1].time_ms > style.max_gap_ms;
    if (starts_run) {
      if (i > 0) end_run(beats[i - 1]);
      keys.push_back({beats[i].time_ms - style.settle_ms, 0.0});
      curve.runs_.push_back({keys.back().time_ms, keys.back().time_ms});
      in_run = 0;
    }
    curve.beat_keys_.push_back(keys.size());
    keys.push_back({beats[i].time_ms, BeatWeight(style, in_run++, beats[i].strength)});
  }
  if (!beats.empty()) end_run(beats.back());
  return curve;
}

}  // namespace gesture::animation
