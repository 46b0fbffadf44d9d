#include "animation/validate.h"

#include <cmath>

#include "core/format.h"

namespace gesture::animation {

namespace {

std::string Where(const Clip& clip, const Track& track) {
  return "clip '" + clip.name() + "' track '" + track.joint + "'";
}

// Calls fn(t) at the sample points of segment [a, b): a, then samples-1 interior points (b is the next segment's a).
template <typename Fn>
void ForSegmentSamples(double a, double b, int samples, Fn fn) {
  for (int i = 0; i < samples; ++i) fn(a + (b - a) * static_cast<double>(i) / samples);
}

// Positions (keys and the interpolated curve) and speeds of one track with every value multiplied by `scale` (1 = as
// written; otherwise the field ends "at amplitude.at_bin_max" and the message shows "scaled (written x scale)").
template <typename Add>
void CheckLimits(const Clip& clip, const Track& track, const JointLimit* joint, const ValidationParams& params,
                 double scale, Add add) {
  const auto& keys = track.keys;
  const std::string at = scale == 1.0 ? "" : " at amplitude.at_bin_max";
  auto shown = [&](double written) {
    return scale == 1.0 ? FormatNumber(written, 4)
                        : FormatNumber(written * scale, 4) + " (" + FormatNumber(written, 4) + " x " +
                              FormatNumber(scale, 4) + ")";
  };
  // Positions at the keys (the values an author wrote).
  bool key_out_of_range = false;
  for (size_t k = 0; k < keys.size(); ++k) {
    const double v = keys[k].value * scale;
    const std::string field = Where(clip, track) + " key " + std::to_string(k) + at;
    if (v > joint->upper) {
      add("clip.position_limit", field,
          "value " + shown(keys[k].value) + " exceeds upper limit " + FormatNumber(joint->upper, 4) + " " +
              joint->Unit());
      key_out_of_range = true;
    } else if (v < joint->lower) {
      add("clip.position_limit", field,
          "value " + shown(keys[k].value) + " is below lower limit " + FormatNumber(joint->lower, 4) + " " +
              joint->Unit());
      key_out_of_range = true;
    }
  }
  // The interpolated curve between keys (cubic segments can overshoot) and its speed.
  for (size_t k = 0; k + 1 < keys.size(); ++k) {
    const std::string field = Where(clip, track) + " keys " + std::to_string(k) + "-" + std::to_string(k + 1) + at;
    if (keys[k].interpolation == Interpolation::kStep) {
      const double jump = keys[k + 1].value - keys[k].value;
      if (jump != 0.0)
        add("clip.velocity_limit", field,
            "step of " + shown(jump) + " " + joint->Unit() + " at " + FormatNumber(keys[k + 1].time_s, 4) +
                " s is an instantaneous jump (velocity limit " + FormatNumber(joint->velocity, 4) + " " +
                joint->VelocityUnit() + "); use linear or cubic");
      continue;
    }
    double worst_speed = 0.0, worst_speed_t = 0.0;
    double worst_over = 0.0, worst_over_v = 0.0, worst_over_t = 0.0;
    ForSegmentSamples(keys[k].time_s, keys[k + 1].time_s, params.samples_per_segment, [&](double t) {
      const double speed = std::abs(track.VelocityAt(t) * scale);
      if (speed > worst_speed) worst_speed = speed, worst_speed_t = t;
      const double v = track.ValueAt(t) * scale;
      const double over = std::max(v - joint->upper, joint->lower - v);
      if (over > worst_over) worst_over = over, worst_over_v = v, worst_over_t = t;
    });
    if (worst_over > 1e-12 && !key_out_of_range)
      add("clip.position_limit", field,
          "curve reaches " + shown(worst_over_v / scale) + " " + joint->Unit() + " at " +
              FormatNumber(worst_over_t, 4) + " s, outside the limits [" + FormatNumber(joint->lower, 4) + ", " +
              FormatNumber(joint->upper, 4) + "]");
    if (worst_speed > joint->velocity * (1.0 + 1e-9))
      add("clip.velocity_limit", field,
          "speed " + shown(worst_speed / scale) + " " + joint->VelocityUnit() + " at " +
              FormatNumber(worst_speed_t, 4) + " s exceeds velocity limit " + FormatNumber(joint->velocity, 4) + " " +
              joint->VelocityUnit());
  }
}

}  // namespace

double PeakDisplacementTime(const Track& track, int samples_per_segment) {
  double best_t = track.keys.front().time_s;
  double best = std::abs(track.keys.front().value);
  for (size_t i = 0; i + 1 < track.keys.size(); ++i) {
    ForSegmentSamples(track.keys[i].time_s, track.keys[i + 1].time_s, samples_per_segment, [&](double t) {
      const double v = std::abs(track.ValueAt(t));
      if (v > best + 1e-12) best = v, best_t = t;
    });
  }
  if (std::abs(track.keys.back().value) > best + 1e-12) best_t = track.keys.back().time_s;
  return best_t;
}

std::vector<Error> ValidateClip(const Clip& clip, const RobotLimits& robot, const ValidationParams& params) {
  std::vector<Error> issues;
  const std::string& file = clip.source();
  auto add = [&](const char* id, const std::string& field, const std::string& message) {
    issues.emplace_back(id, message, Location{.file = file, .field = field});
  };

  for (const Track& track : clip.tracks()) {
    const JointLimit* joint = robot.Find(track.joint);
    if (joint == nullptr) {
      std::string names;
      for (const auto& j : robot.joints) names += (names.empty() ? "" : ", ") + j.name;
      add("clip.unknown_joint", Where(clip, track),
          "joint '" + track.joint + "' is not a movable joint of robot '" + robot.name + "' (" + names + ")");
      continue;
    }
    const size_t before = issues.size();
    CheckLimits(clip, track, joint, params, 1.0, add);
    // Continuous intensity: the clip is also played up to its largest amplitude scale (a smaller scale only moves
    // every value and speed towards 0, which lies inside every joint range). Checked when the written clip passes.
    if (issues.size() == before && clip.MaxAmplitudeScale() > 1.0)
      CheckLimits(clip, track, joint, params, clip.MaxAmplitudeScale(), add);
    const auto& keys = track.keys;
    // Home pose: one-shot clips are layered on the idle pose and cut with fades, so they begin and end at 0.
    if (clip.loop()) {
      if (std::abs(keys.front().value - keys.back().value) > params.home_tolerance || keys.front().time_s != 0.0 ||
          std::abs(keys.back().time_s - clip.duration_s()) > 1e-9)
        add("clip.loop_seam", Where(clip, track),
            "a looping track must have keys at 0 and at duration_s with equal values (got " +
                FormatNumber(keys.front().value, 4) + " at " + FormatNumber(keys.front().time_s, 4) + " s and " +
                FormatNumber(keys.back().value, 4) + " at " + FormatNumber(keys.back().time_s, 4) + " s)");
    } else if (std::abs(keys.front().value) > params.home_tolerance ||
               std::abs(keys.back().value) > params.home_tolerance) {
      add("clip.not_home", Where(clip, track),
          "a one-shot clip must start and end at the home pose 0 (first value " + FormatNumber(keys.front().value, 4) +
              ", last value " + FormatNumber(keys.back().value, 4) + ")");
    }
  }

  // Stroke: the sync point is the moment of peak displacement of the stroke joint.
  const int stroke_track = clip.TrackIndex(clip.stroke_joint());
  if (stroke_track >= 0) {
    const double peak = PeakDisplacementTime(clip.tracks()[stroke_track], params.samples_per_segment);
    if (std::abs(peak - clip.sync().stroke) > params.stroke_tolerance_s)
      issues.emplace_back("clip.stroke_mismatch",
                          "sync.stroke " + FormatNumber(clip.sync().stroke, 4) +
                              " s is not at the peak displacement of '" + clip.stroke_joint() + "' (" +
                              FormatNumber(peak, 4) + " s; tolerance " + FormatNumber(params.stroke_tolerance_s, 4) +
                              " s)",
                          Location{.file = file, .field = "clip '" + clip.name() + "' sync.stroke"});
  }
  return issues;
}

void RequireValid(const Clip& clip, const RobotLimits& robot, const ValidationParams& params) {
  auto issues = ValidateClip(clip, robot, params);
  if (!issues.empty()) throw issues.front();
}

}  // namespace gesture::animation
