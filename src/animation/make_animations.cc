// Writes the shipped animation library (animations/*.json and animations/library.json) from the designs below,
// validating each clip against a URDF first. The committed JSON files are the library; this program is how they
// were made. Usage: gesture_make_animations OUT_DIR URDF
//
// Each emotion has one design at full amplitude and speed ("high"); the "mid" and "low" variants scale every
// joint value (amplitude) and stretch every time (slower), and fade the eye colour towards the idle colour.
#include <nlohmann/json.hpp>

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
};
const BinVariant kBins[] = {{"low", 0.45, 0.7}, {"mid", 0.7, 0.85}, {"high", 1.0, 1.0}};

std::vector<Design> Designs() {
  std::vector<Design> d;
  d.push_back({"neutral", "neck_pitch", 0.2, 0.35, 0.55, 0.9,
               {{"neck_pitch", {{0, 0}, {0.2, 0.06}, {0.35, 0.15}, {0.55, 0.03}, {0.9, 0}}}},
               {0.95, 0.95, 0.95}, {0.95, 0.95, 0.95},
               "A small acknowledging nod (neck pitch forward and back); eyes brighten to white."});
  d.push_back({"joy", "neck_pitch", 0.2, 0.4, 0.8, 1.2,
               {{"neck_pitch", {{0, 0}, {0.2, -0.12}, {0.4, 0.18}, {0.6, -0.05}, {0.8, 0.12}, {1.2, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.3, 0.012}, {0.8, 0.011}, {1.2, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.3, 0.012}, {0.8, 0.011}, {1.2, 0}}},
                {"left_eye_roll", {{0, 0}, {0.35, -0.2}, {0.8, -0.18}, {1.2, 0}}},
                {"right_eye_roll", {{0, 0}, {0.35, 0.2}, {0.8, 0.18}, {1.2, 0}}},
                {"base_yaw", {{0, 0}, {0.3, 0.08}, {0.6, -0.06}, {0.9, 0.04}, {1.2, 0}}}},
               {1.0, 0.80, 0.15}, {1.0, 0.80, 0.15},
               "Bounces up: chin lifts, then two nods (the first, deepest one is the stroke); eyes slide out and "
               "roll into a smile; base wiggles; warm yellow eyes."});
  d.push_back({"sadness", "neck_pitch", 0.35, 0.8, 1.5, 2.4,
               {{"neck_pitch", {{0, 0}, {0.35, 0.15}, {0.8, 0.45}, {1.5, 0.42}, {2.4, 0}}},
                {"neck_roll", {{0, 0}, {0.8, 0.10}, {1.5, 0.08}, {2.4, 0}}},
                {"left_eye_roll", {{0, 0}, {0.7, 0.35}, {1.5, 0.33}, {2.4, 0}}},
                {"right_eye_roll", {{0, 0}, {0.7, -0.35}, {1.5, -0.33}, {2.4, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.6, -0.010}, {1.5, -0.010}, {2.4, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.6, -0.010}, {1.5, -0.010}, {2.4, 0}}}},
               {0.15, 0.30, 0.90}, {0.15, 0.30, 0.90},
               "Droops slowly: head sinks forward and tilts, eyes roll down at the outer corners and withdraw; blue."});
  d.push_back({"anger", "neck_pitch", 0.2, 0.5, 0.9, 1.5,
               {{"neck_pitch", {{0, 0}, {0.2, -0.05}, {0.5, 0.40}, {0.9, 0.36}, {1.5, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.2, 0}, {0.4, 0.013}, {0.9, 0.013}, {1.5, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.2, 0}, {0.4, 0.013}, {0.9, 0.013}, {1.5, 0}}},
                {"left_eye_roll", {{0, 0}, {0.45, -0.30}, {0.9, -0.28}, {1.5, 0}}},
                {"right_eye_roll", {{0, 0}, {0.45, 0.30}, {0.9, 0.28}, {1.5, 0}}}},
               {1.0, 0.08, 0.04}, {1.0, 0.08, 0.04},
               "Leans in sharply: a short wind-up back, then a fast lean forward held; eyes thrust out and "
               "roll into a frown; red."});
  d.push_back({"fear", "neck_pitch", 0.05, 0.3, 1.0, 1.6,
               {{"neck_pitch", {{0, 0}, {0.05, 0}, {0.3, -0.35}, {1.0, -0.30}, {1.6, 0}}},
                {"base_yaw", {{0, 0}, {0.05, 0}, {0.4, 0.35}, {1.0, 0.30}, {1.6, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.3, -0.012}, {1.0, -0.012}, {1.6, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.3, -0.012}, {1.0, -0.012}, {1.6, 0}}},
                {"left_eye_yaw", {{0, 0}, {0.3, -0.20}, {1.0, -0.18}, {1.6, 0}}},
                {"right_eye_yaw", {{0, 0}, {0.3, -0.20}, {1.0, -0.18}, {1.6, 0}}}},
               {0.60, 0.25, 0.90}, {0.60, 0.25, 0.90},
               "Recoils: head pulls back and the base turns away to the left while the eyes keep watching to the "
               "right and withdraw into the head; violet."});
  d.push_back({"surprise", "neck_pitch", 0.05, 0.3, 0.8, 1.4,
               {{"neck_pitch", {{0, 0}, {0.05, 0}, {0.3, -0.30}, {0.8, -0.25}, {1.4, 0}}},
                {"left_eye_stroke", {{0, 0}, {0.15, 0.014}, {0.8, 0.013}, {1.4, 0}}},
                {"right_eye_stroke", {{0, 0}, {0.15, 0.014}, {0.8, 0.013}, {1.4, 0}}},
                {"left_eye_roll", {{0, 0}, {0.3, 0.10}, {0.8, 0.08}, {1.4, 0}}},
                {"right_eye_roll", {{0, 0}, {0.3, -0.10}, {0.8, -0.08}, {1.4, 0}}}},
               {0.30, 0.90, 1.00}, {0.30, 0.90, 1.00},
               "Pops up: eyes shoot out first, then the head snaps back and holds; cyan."});
  d.push_back({"disgust", "base_yaw", 0.1, 0.5, 1.1, 1.8,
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
  d.push_back({"contempt", "neck_roll", 0.2, 0.7, 1.5, 2.2,
               {{"neck_roll", {{0, 0}, {0.2, -0.04}, {0.7, -0.25}, {1.5, -0.22}, {2.2, 0}}},
                {"neck_pitch", {{0, 0}, {0.7, -0.08}, {1.5, -0.07}, {2.2, 0}}},
                {"left_eye_yaw", {{0, 0}, {0.6, 0.20}, {1.5, 0.18}, {2.2, 0}}},
                {"right_eye_yaw", {{0, 0}, {0.6, 0.20}, {1.5, 0.18}, {2.2, 0}}},
                {"left_eye_roll", {{0, 0}, {0.7, 0.20}, {1.5, 0.18}, {2.2, 0}}}},
               {0.85, 0.50, 0.10}, {0.50, 0.30, 0.06},
               "A slow sideways head tilt with the chin up and a sideways look; one eye rolls (asymmetric), the "
               "eyes glow amber, the right one dimmer."});
  return d;
}

// Pretty JSON that keeps small objects and arrays (keys, colours) on one line, so clips stay readable.
void Write(const json& v, int indent, std::string& out) {
  const std::string flat = v.dump();
  if (flat.size() + static_cast<size_t>(indent) <= 110 || !(v.is_object() || v.is_array())) {
    out += flat;
    return;
  }
  const std::string pad(static_cast<size_t>(indent) + 2, ' ');
  out += v.is_object() ? "{\n" : "[\n";
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (!first) out += ",\n";
    first = false;
    out += pad;
    if (v.is_object()) out.append(json(it.key()).dump()).append(": ");
    Write(*it, indent + 2, out);
  }
  out.append("\n").append(static_cast<size_t>(indent), ' ').append(v.is_object() ? "}" : "]");
}

std::string Pretty(const json& v) {
  std::string out;
  Write(v, 0, out);
  return out + "\n";
}

Rgb Mix(const Rgb& a, const Rgb& b, double s) {
  return {a.r + (b.r - a.r) * s, a.g + (b.g - a.g) * s, a.b + (b.b - a.b) * s};
}

double R(double v, double q) { return std::round(v / q) / std::round(1.0 / q); }  // q = 10^-n  // round to keep the JSON readable

Clip MakeClip(const Design& d, const BinVariant& bin) {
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
  std::vector<EyeKey> eyes = {
      {0.0, {kIdleColour, kIdleColour}, Interpolation::kLinear},
      {T(d.ready), {round_rgb(left), round_rgb(right)}, Interpolation::kLinear},
      {T(d.relax), {round_rgb(left), round_rgb(right)}, Interpolation::kLinear},
      {duration, {kIdleColour, kIdleColour}, Interpolation::kLinear}};
  const std::string name = d.emotion + "_" + bin.name;
  ClipMetadata meta{d.emotion, bin.name, "gesture_make_animations (src/animation/make_animations.cc)",
                    d.notes + " Bin '" + bin.name + "': amplitude x" + std::to_string(bin.amplitude).substr(0, 4) +
                        ", speed x" + std::to_string(bin.speed).substr(0, 4) + "."};
  return Clip(name, name + ".json", duration, false, d.stroke_joint,
              {0.0, T(d.ready), T(d.stroke), T(d.relax), duration}, tracks, eyes, meta);
}

Clip MakeIdle() {
  std::vector<Track> tracks = {
      {"neck_pitch", {{0, 0, Interpolation::kCubic}, {2.0, 0.02, Interpolation::kCubic}, {4.0, 0, Interpolation::kCubic}}, {}},
      {"neck_roll", {{0, 0, Interpolation::kCubic}, {1.0, 0.006, Interpolation::kCubic}, {3.0, -0.006, Interpolation::kCubic}, {4.0, 0, Interpolation::kCubic}}, {}},
      {"left_eye_stroke", {{0, 0, Interpolation::kCubic}, {2.0, 0.001, Interpolation::kCubic}, {4.0, 0, Interpolation::kCubic}}, {}},
      {"right_eye_stroke", {{0, 0, Interpolation::kCubic}, {2.0, 0.001, Interpolation::kCubic}, {4.0, 0, Interpolation::kCubic}}, {}}};
  std::vector<EyeKey> eyes = {{0.0, {kIdleColour, kIdleColour}, Interpolation::kStep}};
  ClipMetadata meta{"", "", "gesture_make_animations (src/animation/make_animations.cc)",
                    "Idle/breathing base layer, looping every 4 s: a 0.02 rad neck pitch breath, a tiny head sway "
                    "and a 1 mm eye stroke; pale blue-white eyes. Added to every pose."};
  return Clip("idle_breathing", "idle_breathing.json", 4.0, true, "neck_pitch", {0.0, 1.0, 2.0, 3.0, 4.0}, tracks,
              eyes, meta);
}

}  // namespace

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
      json doc = ClipToJson(clip);
      doc["$schema"] = "clip.schema.json";
      gesture::WriteFileAtomic(out + "/" + clip.name() + ".json", Pretty(doc));
    };
    write(MakeIdle());
    json index = {{"$schema", "library.schema.json"},
                  {"format", "gesture-library/1"},
                  {"name", "haru-basic"},
                  {"notes", "The 8 BEAT emotions x 3 intensity bins, made by gesture_make_animations."},
                  {"bins", json::array()},
                  {"idle", "idle_breathing.json"},
                  {"clips", json::object()}};
    index["bins"] = json::array({{{"name", "low"}, {"min", 0.0}, {"max", 0.4}},
                                 {{"name", "mid"}, {"min", 0.4}, {"max", 0.7}},
                                 {{"name", "high"}, {"min", 0.7}, {"max", 1.0}}});
    for (const Design& d : Designs()) {
      for (const BinVariant& bin : kBins) {
        Clip clip = MakeClip(d, bin);
        write(clip);
        index["clips"][d.emotion][bin.name] = json::array({clip.name() + ".json"});
      }
    }
    // keep the index in the designs' order (nlohmann sorts object keys; that is fine and deterministic)
    gesture::WriteFileAtomic(out + "/library.json", Pretty(index));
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
