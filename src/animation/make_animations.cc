// Writes the shipped animation library (animations/*.json and animations/library.json) from the designs below,
// validating each clip against a URDF first. The committed JSON files are the library; this program is how they
// were made. Usage: gesture_make_animations OUT_DIR URDF
//
// Each emotion has two designs at full amplitude and speed ("high"): variant a (file <emotion>_<bin>.json) and
// variant b (<emotion>_<bin>_b.json, same character and sync-point order, another motion: mirrored direction, other
// joint emphasis or wind-up). The "mid" and "low" bins scale every joint value (amplitude) and stretch every time
// (slower), and fade the eye colour towards the idle colour. Every clip gets an "amplitude" range for continuous
// intensity inside its bin (kBins), capped so the clip at its largest scale still passes the URDF limits.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "animation/clip.h"
#include "animation/validate.h"
#include "core/error.h"
#include "core/file_util.h"

namespace {

using namespace gesture::animation;
using nlohmann::json;

struct TrackDesign {
  std::string joint;
  std::vector<std::pair<double, double>> keys;  // (time_s, value); cubic everywhere
};

struct Design {
  std::string emotion;
  std::string variant;  // "" (variant a) or "_b": appended to the clip name
  std::string stroke_joint;
  double ready = 0, stroke = 0, relax = 0, duration = 0;  // seconds at full speed
  std::vector<TrackDesign> tracks;
  Rgb left, right;  // eye colour at full intensity
  std::string notes;
};

const Rgb kIdleColour{0.80, 0.85, 1.00};

struct BinVariant {
  const char* name;
  double amplitude;  // joint values x this
  double speed;      // times / this
  // Continuous intensity: the clip's "amplitude" range (scale at the bin's min and max intensity), so the effective
  // amplitude grows through the bins: low 0.36..0.54, mid 0.60..0.81, high 0.85..1.15 of the design (at_bin_max
  // is lowered per clip where the URDF limits leave less room).
  double at_bin_min, at_bin_max;
};
// The clip designs are tables: one clip per block, its numbers on a line, as an animator reads them.
// clang-format off
const BinVariant kBins[] = {{"low", 0.45, 0.7, 0.8, 1.2}, {"mid", 0.7, 0.85, 0.85, 1.15}, {"high", 1.0, 1.0, 0.85, 1.15}};

std::vector<Design> Designs() {
  std::vector<Design> d;
  d.push_back({"neutral", "", "neck_pitch", 0.2, 0.35, 0.55, 0.9,
               {{"neck_pitch", {{0, 0}, {0.2, 0.06}, {0.35, 0.15}, {0.55, 0.03}, {0.9, 0}}}},
               {0.95, 0.95, 0.95}, {0.95, 0.95, 0.95},
               "A small acknowledging nod (neck pitch forward and back); eyes brighten to white."});
  d.push_back({"joy", "", "neck_pitch", 0.2, 0.4, 0.8, 1.2,
               {{"neck_pitch", {{0, 0}, {0.2, -0.12}, {0.4, 0.18}, {0.6, -0.05}, {0.8, 0.12}, {1.2, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.3, 0.012}, {0.8, 0.011}, {1.2, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.3, 0.012}, {0.8, 0.011}, {1.2, 0}}},
                {"left_eye_roll", {{0, 0}, {0.35, -0.2}, {0.8, -0.18}, {1.2, 0}}},
                {"right_eye_roll", {{0, 0}, {0.35, 0.2}, {0.8, 0.18}, {1.2, 0}}},
                {"base_yaw", {{0, 0}, {0.3, 0.08}, {0.6, -0.06}, {0.9, 0.04}, {1.2, 0}}}},
               {1.0, 0.80, 0.15}, {1.0, 0.80, 0.15},
               "Bounces up: chin lifts, then two nods (the first, deepest one is the stroke); eyes slide out and "
               "roll into a smile; base wiggles; warm yellow eyes."});
  d.push_back({"sadness", "", "neck_pitch", 0.35, 0.8, 1.5, 2.4,
               {{"neck_pitch", {{0, 0}, {0.35, 0.15}, {0.8, 0.45}, {1.5, 0.42}, {2.4, 0}}},
                {"neck_roll", {{0, 0}, {0.8, 0.10}, {1.5, 0.08}, {2.4, 0}}},
                {"left_eye_roll", {{0, 0}, {0.7, 0.35}, {1.5, 0.33}, {2.4, 0}}},
                {"right_eye_roll", {{0, 0}, {0.7, -0.35}, {1.5, -0.33}, {2.4, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.6, -0.010}, {1.5, -0.010}, {2.4, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.6, -0.010}, {1.5, -0.010}, {2.4, 0}}}},
               {0.15, 0.30, 0.90}, {0.15, 0.30, 0.90},
               "Droops slowly: head sinks forward and tilts, eyes roll down at the outer corners and withdraw; blue."});
  d.push_back({"anger", "", "neck_pitch", 0.2, 0.5, 0.9, 1.5,
               {{"neck_pitch", {{0, 0}, {0.2, -0.05}, {0.5, 0.40}, {0.9, 0.36}, {1.5, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.2, 0}, {0.4, 0.013}, {0.9, 0.013}, {1.5, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.2, 0}, {0.4, 0.013}, {0.9, 0.013}, {1.5, 0}}},
                {"left_eye_roll", {{0, 0}, {0.45, -0.30}, {0.9, -0.28}, {1.5, 0}}},
                {"right_eye_roll", {{0, 0}, {0.45, 0.30}, {0.9, 0.28}, {1.5, 0}}}},
               {1.0, 0.08, 0.04}, {1.0, 0.08, 0.04},
               "Leans in sharply: a short wind-up back, then a fast lean forward held; eyes thrust out and "
               "roll into a frown; red."});
  d.push_back({"fear", "", "neck_pitch", 0.05, 0.3, 1.0, 1.6,
               {{"neck_pitch", {{0, 0}, {0.05, 0}, {0.3, -0.35}, {1.0, -0.30}, {1.6, 0}}},
                {"base_yaw", {{0, 0}, {0.05, 0}, {0.4, 0.35}, {1.0, 0.30}, {1.6, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.3, -0.012}, {1.0, -0.012}, {1.6, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.3, -0.012}, {1.0, -0.012}, {1.6, 0}}},
                {"left_eye_yaw", {{0, 0}, {0.3, -0.20}, {1.0, -0.18}, {1.6, 0}}},
                {"right_eye_yaw", {{0, 0}, {0.3, -0.20}, {1.0, -0.18}, {1.6, 0}}}},
               {0.60, 0.25, 0.90}, {0.60, 0.25, 0.90},
               "Recoils: head pulls back and the base turns away to the left while the eyes keep watching to the "
               "right and withdraw into the head; violet."});
  d.push_back({"surprise", "", "neck_pitch", 0.05, 0.3, 0.8, 1.4,
               {{"neck_pitch", {{0, 0}, {0.05, 0}, {0.3, -0.30}, {0.8, -0.25}, {1.4, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.15, 0.014}, {0.8, 0.013}, {1.4, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.15, 0.014}, {0.8, 0.013}, {1.4, 0}}},
                {"left_eye_roll", {{0, 0}, {0.3, 0.10}, {0.8, 0.08}, {1.4, 0}}},
                {"right_eye_roll", {{0, 0}, {0.3, -0.10}, {0.8, -0.08}, {1.4, 0}}}},
               {0.30, 0.90, 1.00}, {0.30, 0.90, 1.00},
               "Pops up: eyes shoot out first, then the head snaps back and holds; cyan."});
  d.push_back({"disgust", "", "base_yaw", 0.1, 0.5, 1.1, 1.8,
               {{"base_yaw", {{0, 0}, {0.1, 0}, {0.5, -0.45}, {1.1, -0.40}, {1.8, 0}}},
                {"neck_roll", {{0, 0}, {0.55, 0.20}, {1.1, 0.17}, {1.8, 0}}},
                {"neck_pitch", {{0, 0}, {0.5, -0.08}, {1.1, -0.06}, {1.8, 0}}},
                {"left_eye_yaw", {{0, 0}, {0.5, 0.15}, {1.1, 0.13}, {1.8, 0}}},
                {"right_eye_yaw", {{0, 0}, {0.5, 0.15}, {1.1, 0.13}, {1.8, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.5, -0.006}, {1.1, -0.006}, {1.8, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.5, -0.006}, {1.1, -0.006}, {1.8, 0}}}},
               {0.40, 0.80, 0.10}, {0.40, 0.80, 0.10},
               "Turns away: base turns to the right with a head roll and chin up, eyes glance back sideways and "
               "narrow in; green."});
  d.push_back({"contempt", "", "neck_roll", 0.2, 0.7, 1.5, 2.2,
               {{"neck_roll", {{0, 0}, {0.2, -0.04}, {0.7, -0.25}, {1.5, -0.22}, {2.2, 0}}},
                {"neck_pitch", {{0, 0}, {0.7, -0.08}, {1.5, -0.07}, {2.2, 0}}},
                {"left_eye_yaw", {{0, 0}, {0.6, 0.20}, {1.5, 0.18}, {2.2, 0}}},
                {"right_eye_yaw", {{0, 0}, {0.6, 0.20}, {1.5, 0.18}, {2.2, 0}}},
                {"left_eye_roll", {{0, 0}, {0.7, 0.20}, {1.5, 0.18}, {2.2, 0}}}},
               {0.85, 0.50, 0.10}, {0.50, 0.30, 0.06},
               "A slow sideways head tilt with the chin up and a sideways look; one eye rolls (asymmetric), the "
               "eyes glow amber, the right one dimmer."});

  // Variant b of each emotion: same character, same sync times (start < ready < stroke < relax < end) and the same
  // stroke-joint peak and hold as variant a (so a gesture blended after the other variant still peaks at its own
  // stroke), a different motion around it.
  d.push_back({"neutral", "_b", "neck_pitch", 0.2, 0.35, 0.55, 0.9,
               {{"neck_pitch", {{0, 0}, {0.2, 0.05}, {0.35, 0.15}, {0.55, 0.03}, {0.9, 0}}},
                {"neck_roll", {{0, 0}, {0.3, 0.06}, {0.55, 0.04}, {0.9, 0}}},
                {"left_eye_yaw", {{0, 0}, {0.3, 0.08}, {0.55, 0.06}, {0.9, 0}}},
                {"right_eye_yaw", {{0, 0}, {0.3, 0.08}, {0.55, 0.06}, {0.9, 0}}}},
               {0.95, 0.95, 0.95}, {0.95, 0.95, 0.95},
               "Variant b: the nod with the head tilting to the side and a short sideways glance; white."});
  d.push_back({"joy", "_b", "neck_pitch", 0.2, 0.4, 0.8, 1.2,
               {{"neck_pitch", {{0, 0}, {0.2, -0.08}, {0.4, 0.18}, {0.6, 0.02}, {0.8, 0.10}, {1.2, 0}}},
                {"neck_roll", {{0, 0}, {0.4, 0.15}, {0.8, 0.12}, {1.2, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.3, 0.010}, {0.8, 0.009}, {1.2, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.3, 0.010}, {0.8, 0.009}, {1.2, 0}}},
                {"left_eye_roll", {{0, 0}, {0.35, -0.25}, {0.8, -0.22}, {1.2, 0}}},
                {"right_eye_roll", {{0, 0}, {0.35, 0.25}, {0.8, 0.22}, {1.2, 0}}},
                {"base_yaw", {{0, 0}, {0.3, -0.08}, {0.6, 0.06}, {0.9, -0.04}, {1.2, 0}}}},
               {1.0, 0.80, 0.15}, {1.0, 0.80, 0.15},
               "Variant b: chin up and a nod with a happy head tilt; the base wiggles the other way first; eyes "
               "roll into a wider smile; warm yellow."});
  d.push_back({"sadness", "_b", "neck_pitch", 0.35, 0.8, 1.5, 2.4,
               {{"neck_pitch", {{0, 0}, {0.35, 0.12}, {0.8, 0.45}, {1.5, 0.42}, {2.4, 0}}},
                {"neck_roll", {{0, 0}, {0.8, -0.12}, {1.5, -0.10}, {2.4, 0}}},
                {"base_yaw", {{0, 0}, {0.8, 0.15}, {1.5, 0.13}, {2.4, 0}}},
                {"left_eye_roll", {{0, 0}, {0.7, 0.30}, {1.5, 0.28}, {2.4, 0}}},
                {"right_eye_roll", {{0, 0}, {0.7, -0.30}, {1.5, -0.28}, {2.4, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.6, -0.012}, {1.5, -0.011}, {2.4, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.6, -0.012}, {1.5, -0.011}, {2.4, 0}}}},
               {0.15, 0.30, 0.90}, {0.15, 0.30, 0.90},
               "Variant b: sinks forward while turning slightly away, the head tilting the other way; eyes roll down "
               "and withdraw further; blue."});
  d.push_back({"anger", "_b", "neck_pitch", 0.2, 0.5, 0.9, 1.5,
               {{"neck_pitch", {{0, 0}, {0.2, -0.08}, {0.5, 0.40}, {0.9, 0.36}, {1.5, 0}}},
                {"base_yaw", {{0, 0}, {0.2, -0.10}, {0.5, 0.30}, {0.9, 0.25}, {1.5, 0}}},
                {"neck_roll", {{0, 0}, {0.5, 0.12}, {0.9, 0.10}, {1.5, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.2, 0}, {0.4, 0.012}, {0.9, 0.012}, {1.5, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.2, 0}, {0.4, 0.012}, {0.9, 0.012}, {1.5, 0}}},
                {"left_eye_roll", {{0, 0}, {0.45, -0.25}, {0.9, -0.24}, {1.5, 0}}},
                {"right_eye_roll", {{0, 0}, {0.45, 0.25}, {0.9, 0.24}, {1.5, 0}}}},
               {1.0, 0.08, 0.04}, {1.0, 0.08, 0.04},
               "Variant b: a deeper wind-up back with the base turning away, then lean in and turn to face the "
               "listener, the head rolling into it; eyes thrust out and frown; red."});
  d.push_back({"fear", "_b", "neck_pitch", 0.05, 0.3, 1.0, 1.6,
               {{"neck_pitch", {{0, 0}, {0.05, 0}, {0.3, -0.35}, {1.0, -0.30}, {1.6, 0}}},
                {"base_yaw", {{0, 0}, {0.05, 0}, {0.4, -0.35}, {1.0, -0.30}, {1.6, 0}}},
                {"neck_roll", {{0, 0}, {0.3, -0.08}, {1.0, -0.07}, {1.6, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.3, -0.012}, {1.0, -0.012}, {1.6, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.3, -0.012}, {1.0, -0.012}, {1.6, 0}}},
                {"left_eye_yaw", {{0, 0}, {0.3, 0.20}, {1.0, 0.18}, {1.6, 0}}},
                {"right_eye_yaw", {{0, 0}, {0.3, 0.20}, {1.0, 0.18}, {1.6, 0}}}},
               {0.60, 0.25, 0.90}, {0.60, 0.25, 0.90},
               "Variant b (mirrored): head pulls back and the base turns away to the right, the head cowering "
               "sideways, while the eyes keep watching to the left and withdraw; violet."});
  d.push_back({"surprise", "_b", "neck_pitch", 0.05, 0.3, 0.8, 1.4,
               {{"neck_pitch", {{0, 0}, {0.05, 0}, {0.3, -0.30}, {0.8, -0.25}, {1.4, 0}}},
                // The tilt and turn ease off during the hold, so the picture changes most at the stroke (the
                // slower base would otherwise keep turning and move the frame-measured peak ~100 ms late).
                {"neck_roll", {{0, 0}, {0.3, 0.12}, {0.8, 0.05}, {1.4, 0}}},
                {"base_yaw", {{0, 0}, {0.3, 0.10}, {0.8, 0.03}, {1.4, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.15, 0.013}, {0.8, 0.012}, {1.4, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.15, 0.013}, {0.8, 0.012}, {1.4, 0}}}},
               {0.30, 0.90, 1.00}, {0.30, 0.90, 1.00},
               "Variant b: eyes shoot out first, then the head snaps back with a quizzical tilt and a small turn (no eye roll); "
               "cyan."});
  d.push_back({"disgust", "_b", "base_yaw", 0.1, 0.5, 1.1, 1.8,
               {{"base_yaw", {{0, 0}, {0.1, 0}, {0.5, 0.45}, {1.1, 0.40}, {1.8, 0}}},
                {"neck_roll", {{0, 0}, {0.55, -0.20}, {1.1, -0.17}, {1.8, 0}}},
                {"neck_pitch", {{0, 0}, {0.5, -0.10}, {1.1, -0.08}, {1.8, 0}}},
                {"left_eye_yaw", {{0, 0}, {0.5, -0.15}, {1.1, -0.13}, {1.8, 0}}},
                {"right_eye_yaw", {{0, 0}, {0.5, -0.15}, {1.1, -0.13}, {1.8, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.5, -0.006}, {1.1, -0.006}, {1.8, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.5, -0.006}, {1.1, -0.006}, {1.8, 0}}}},
               {0.40, 0.80, 0.10}, {0.40, 0.80, 0.10},
               "Variant b (mirrored): the base turns away to the left with a head roll the other way and the chin "
               "up, eyes glance back sideways and narrow in; green."});
  d.push_back({"contempt", "_b", "neck_roll", 0.2, 0.7, 1.5, 2.2,
               {{"neck_roll", {{0, 0}, {0.2, 0.04}, {0.7, 0.25}, {1.5, 0.22}, {2.2, 0}}},
                {"neck_pitch", {{0, 0}, {0.7, -0.08}, {1.5, -0.07}, {2.2, 0}}},
                {"left_eye_yaw", {{0, 0}, {0.6, -0.20}, {1.5, -0.18}, {2.2, 0}}},
                {"right_eye_yaw", {{0, 0}, {0.6, -0.20}, {1.5, -0.18}, {2.2, 0}}},
                {"right_eye_roll", {{0, 0}, {0.7, -0.20}, {1.5, -0.18}, {2.2, 0}}}},
               {0.50, 0.30, 0.06}, {0.85, 0.50, 0.10},
               "Variant b (mirrored): a slow tilt to the other side with the chin up and a sideways look the other "
               "way; the other eye rolls; amber, the left one dimmer."});
  return d;
}
// clang-format on

// The largest amplitude scale (to 0.01) at which the clip still passes ValidateClip, searched up to `cap`.
double ScaleHeadroom(const Clip& clip, const RobotLimits& robot, double cap) {
  double lo = 1.0, hi = cap;
  if (ValidateClip(ScaleAmplitude(clip, hi), robot).empty()) return cap;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ValidateClip(ScaleAmplitude(clip, mid), robot).empty() ? lo : hi) = mid;
  }
  return std::floor(lo * 100.0) / 100.0;
}

Rgb Mix(const Rgb& a, const Rgb& b, double s) {
  return {a.r + (b.r - a.r) * s, a.g + (b.g - a.g) * s, a.b + (b.b - a.b) * s};
}

// Rounds to q = 10^-n, to keep the JSON readable.
double R(double v, double q) { return std::round(v / q) / std::round(1.0 / q); }

Clip MakeClip(const Design& d, const BinVariant& bin, const RobotLimits& robot) {
  const double tq = 0.001, vq = 1e-4;
  auto T = [&](double t) { return R(t / bin.speed, tq); };
  std::vector<Track> tracks;
  for (const auto& td : d.tracks) {
    Track track;
    track.joint = td.joint;
    for (const auto& [t, v] : td.keys) track.keys.push_back({T(t), R(v * bin.amplitude, vq), Interpolation::kCubic});
    tracks.push_back(track);
  }
  const double duration = T(d.duration);
  const Rgb left = Mix(kIdleColour, d.left, 0.4 + 0.6 * bin.amplitude);
  const Rgb right = Mix(kIdleColour, d.right, 0.4 + 0.6 * bin.amplitude);
  auto round_rgb = [](Rgb c) { return Rgb{R(c.r, 0.001), R(c.g, 0.001), R(c.b, 0.001)}; };
  std::vector<EyeKey> eyes = {{0.0, {kIdleColour, kIdleColour}, Interpolation::kLinear},
                              {T(d.ready), {round_rgb(left), round_rgb(right)}, Interpolation::kLinear},
                              {T(d.relax), {round_rgb(left), round_rgb(right)}, Interpolation::kLinear},
                              {duration, {kIdleColour, kIdleColour}, Interpolation::kLinear}};
  const std::string name = d.emotion + "_" + bin.name + d.variant;
  ClipMetadata meta{d.emotion, bin.name, "gesture_make_animations (src/animation/make_animations.cc)",
                    d.notes + " Bin '" + bin.name + "': amplitude x" + std::to_string(bin.amplitude).substr(0, 4) +
                        ", speed x" + std::to_string(bin.speed).substr(0, 4) + "."};
  Clip clip(name, name + ".json", duration, false, d.stroke_joint, {0.0, T(d.ready), T(d.stroke), T(d.relax), duration},
            tracks, eyes, meta);
  const double at_max = ScaleHeadroom(clip, robot, bin.at_bin_max);
  const AmplitudeRange amplitude{std::min(bin.at_bin_min, at_max), at_max};
  return Clip(name, name + ".json", duration, false, d.stroke_joint, clip.sync(), tracks, eyes, meta, amplitude);
}

Clip MakeIdle() {
  std::vector<Track> tracks = {
      {"neck_pitch",
       {{0, 0, Interpolation::kCubic}, {2.0, 0.02, Interpolation::kCubic}, {4.0, 0, Interpolation::kCubic}},
       {}},
      {"neck_roll",
       {{0, 0, Interpolation::kCubic},
        {1.0, 0.006, Interpolation::kCubic},
        {3.0, -0.006, Interpolation::kCubic},
        {4.0, 0, Interpolation::kCubic}},
       {}},
      {"left_eye_stroke",
       {{0, 0, Interpolation::kCubic}, {2.0, 0.001, Interpolation::kCubic}, {4.0, 0, Interpolation::kCubic}},
       {}},
      {"right_eye_stroke",
       {{0, 0, Interpolation::kCubic}, {2.0, 0.001, Interpolation::kCubic}, {4.0, 0, Interpolation::kCubic}},
       {}}};
  std::vector<EyeKey> eyes = {{0.0, {kIdleColour, kIdleColour}, Interpolation::kStep}};
  ClipMetadata meta{"", "", "gesture_make_animations (src/animation/make_animations.cc)",
                    "Idle/breathing base layer, looping every 4 s: a 0.02 rad neck pitch breath, a tiny head sway "
                    "and a 1 mm eye stroke; pale blue-white eyes. Added to every pose."};
  return Clip("idle_breathing", "idle_breathing.json", 4.0, true, "neck_pitch", {0.0, 1.0, 2.0, 3.0, 4.0}, tracks, eyes,
              meta);
}

}  // namespace

// The beat layer's styles (docs/animation-format.md, "Beat styles"): high arousal (anger, joy, surprise, fear)
// larger and quicker, sadness small and slow, neutral between; contempt and disgust tilt to one side (a rebound
// of the same sign: the head comes back only part of the way).
json BeatStyles() {
  auto style = [](json joints, double spacing_ms, double min_strength, double rebound, double settle_ms) {
    return json{{"joints", std::move(joints)},  {"min_spacing_ms", spacing_ms},
                {"min_strength", min_strength}, {"rebound", rebound},
                {"settle_ms", settle_ms},       {"max_gap_ms", std::max(900.0, 2.0 * settle_ms)}};
  };
  return {
      {"anger", style({{"neck_pitch", 0.09}, {"base_yaw", 0.025}}, 260, 0.15, -0.6, 160)},
      {"joy", style({{"neck_pitch", 0.07}, {"neck_roll", 0.035}}, 280, 0.15, -0.7, 170)},
      {"surprise",
       style({{"neck_pitch", -0.07}, {"left_eye_stroke", 0.004}, {"right_eye_stroke", 0.004}}, 300, 0.2, -0.6, 180)},
      {"fear", style({{"neck_pitch", 0.06}, {"base_yaw", -0.02}}, 260, 0.2, -0.8, 150)},
      {"neutral", style({{"neck_pitch", 0.05}}, 380, 0.25, -0.5, 220)},
      {"sadness", style({{"neck_pitch", 0.04}}, 600, 0.3, -0.3, 350)},
      {"contempt", style({{"neck_roll", 0.08}, {"neck_pitch", -0.03}}, 420, 0.25, 0.35, 240)},
      {"disgust", style({{"neck_roll", -0.07}, {"base_yaw", -0.04}}, 400, 0.25, 0.4, 230)},
  };
}

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: gesture_make_animations OUT_DIR URDF\n";
    return 2;
  }
  const std::string out = argv[1];
  try {
    const RobotLimits robot = LoadRobotLimits(argv[2]);
    int failures = 0;
    auto write = [&](const Clip& clip) {
      for (const auto& issue : ValidateClip(clip, robot)) {
        std::cerr << issue.what() << "\n";
        ++failures;
      }
      gesture::WriteFileAtomic(out + "/" + clip.name() + ".json", ClipFileText(clip));
    };
    write(MakeIdle());
    json index = {{"$schema", "library.schema.json"},
                  {"format", "gesture-library/1"},
                  {"name", "haru-basic"},
                  {"notes",
                   "The 8 BEAT emotions x 3 intensity bins, two variants each (a: <emotion>_<bin>.json, "
                   "b: <emotion>_<bin>_b.json), made by gesture_make_animations."},
                  {"bins", json::array()},
                  {"idle", "idle_breathing.json"},
                  {"clips", json::object()}};
    index["bins"] = json::array({{{"name", "low"}, {"min", 0.0}, {"max", 0.4}},
                                 {{"name", "mid"}, {"min", 0.4}, {"max", 0.7}},
                                 {{"name", "high"}, {"min", 0.7}, {"max", 1.0}}});
    for (const Design& d : Designs()) {  // variant a of every emotion first, so it is clips[0] of each bin
      for (const BinVariant& bin : kBins) {
        Clip clip = MakeClip(d, bin, robot);
        write(clip);
        json& files = index["clips"][d.emotion][bin.name];
        if (files.is_null()) files = json::array();
        files.push_back(clip.name() + ".json");
      }
    }
    index["beats"] = BeatStyles();
    // keep the index in the designs' order (nlohmann sorts object keys; that is fine and deterministic)
    gesture::WriteFileAtomic(out + "/library.json", CompactJsonText(index));
    if (failures) {
      std::cerr << failures << " validation issue(s)\n";
      return 1;
    }
  } catch (const gesture::Error& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
