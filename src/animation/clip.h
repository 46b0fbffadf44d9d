// Animation clips: per-joint keyframe tracks, BML sync points, an optional eye-screen colour track, metadata.
// File format: docs/animation-format.md (schema: animations/clip.schema.json).
//
// Usage:
//   gesture::animation::Clip clip = gesture::animation::LoadClip("animations/joy_high.json");
//   gesture::animation::ClipSample s = clip.Sample(0.4);           // seconds from clip start
//   for (size_t i = 0; i < clip.tracks().size(); ++i) use(clip.tracks()[i].joint, s.values[i]);
//   if (s.eyes) use(s.eyes->left, s.eyes->right);
// A Clip is immutable after loading; Sample() is const and allocation-free with the out-parameter overload.
// Loading checks the structure only (required fields, types, ordering); limits against a robot are checked by
// ValidateClip in animation/validate.h.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gesture::animation {

// How the value moves from a key to the next one (the interpolation is stored on the earlier key).
//   linear: straight line;  step: hold the key's value until the next key;
//   cubic:  Hermite spline; interior tangents are Catmull-Rom ((p[i+1]-p[i-1])/(t[i+1]-t[i-1])), except at a
//           local extremum or a plateau (both neighbours on the same side), where the tangent is 0 so the curve
//           peaks exactly at the key, and limited to 3x the smaller neighbouring secant (Fritsch-Carlson) so a
//           monotone run of keys gives a monotone curve (no overshoot); the first and last keys have zero slope.
enum class Interpolation { kLinear, kCubic, kStep };

std::string_view InterpolationName(Interpolation interpolation);

struct Key {
  double time_s = 0.0;
  double value = 0.0;  // rad for revolute joints, m for prismatic ones; 0 = home pose
  Interpolation interpolation = Interpolation::kLinear;
};

// One joint's keyframes, strictly increasing in time. Before the first key the first value holds; after the
// last key the last value holds.
struct Track {
  std::string joint;
  std::vector<Key> keys;
  std::vector<double> tangents;  // per key, derived from the keys at load time (used by cubic segments)

  double ValueAt(double time_s) const;
  double VelocityAt(double time_s) const;  // d value / dt of the interpolated curve (0 on step segments)
  // Index of the key that starts the segment containing time_s (0 before the first key, last after the end).
  size_t SegmentAt(double time_s) const;
};

// BML sync points in seconds from clip start; start <= ready <= stroke <= relax <= end <= duration_s.
struct SyncPoints {
  double start = 0.0;
  double ready = 0.0;
  double stroke = 0.0;
  double relax = 0.0;
  double end = 0.0;
};

struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;  // 0..1
};

struct EyeColors {
  Rgb left;
  Rgb right;
};

struct EyeKey {
  double time_s = 0.0;
  EyeColors colors;
  Interpolation interpolation = Interpolation::kLinear;  // cubic is treated as linear for colours
};

// Continuous intensity (optional, one-shot clips): the joint values are scaled around the home pose (0) by a factor
// that goes linearly from at_bin_min (predicted intensity at the bin's min) to at_bin_max (at the bin's max); see
// AmplitudeScale in animation/library.h. Parsing requires both finite, > 0 and at_bin_min <= at_bin_max.
struct AmplitudeRange {
  double at_bin_min = 1.0;
  double at_bin_max = 1.0;
};

struct ClipMetadata {
  std::string emotion;        // canonical emotion name (core/emotion.h), or "" for clips without one (idle)
  std::string intensity_bin;  // bin name from the library index ("low", "mid", "high"), "" for idle
  std::string author;
  std::string notes;
};

// What a clip gives at one instant: one value per track (same order as Clip::tracks()) and the eye colours
// when the clip has an eye track.
struct ClipSample {
  std::vector<double> values;
  std::optional<EyeColors> eyes;
};

class Clip {
 public:
  Clip() = default;
  Clip(std::string name, std::string source, double duration_s, bool loop, std::string stroke_joint, SyncPoints sync,
       std::vector<Track> tracks, std::vector<EyeKey> eye_keys, ClipMetadata metadata,
       std::optional<AmplitudeRange> amplitude = std::nullopt);

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }  // file it was loaded from ("" if built in memory)
  double duration_s() const { return duration_s_; }
  bool loop() const { return loop_; }
  // The joint whose peak displacement defines the stroke sync point.
  const std::string& stroke_joint() const { return stroke_joint_; }
  const SyncPoints& sync() const { return sync_; }
  const std::vector<Track>& tracks() const { return tracks_; }
  const std::vector<EyeKey>& eye_keys() const { return eye_keys_; }
  const ClipMetadata& metadata() const { return metadata_; }
  // The "amplitude" field; nullopt = always played at scale 1.
  const std::optional<AmplitudeRange>& amplitude() const { return amplitude_; }
  // The largest scale the clip is played at: max(at_bin_min, at_bin_max), or 1 without "amplitude".
  double MaxAmplitudeScale() const;
  // Index into tracks() of a joint, or -1.
  int TrackIndex(const std::string& joint) const;
  // +1 when the stroke is a maximum of the stroke joint (value at the stroke above the value at the clip's start),
  // -1 when it is a minimum, 0 when they are equal or the clip has no track for its stroke joint.
  int StrokeDirection() const;

  // Samples at time_s seconds from clip start. Looping clips wrap time_s into [0, duration_s); others clamp.
  ClipSample Sample(double time_s) const;
  void Sample(double time_s, ClipSample& out) const;
  std::optional<EyeColors> EyesAt(double time_s) const;

 private:
  double LocalTime(double time_s) const;

  std::string name_;
  std::string source_;
  double duration_s_ = 0.0;
  bool loop_ = false;
  std::string stroke_joint_;
  SyncPoints sync_;
  std::vector<Track> tracks_;
  std::vector<EyeKey> eye_keys_;
  ClipMetadata metadata_;
  std::optional<AmplitudeRange> amplitude_;
};

// A copy of the clip with every joint key value (and so the whole curve and its speed) multiplied by `scale`:
// the motion scaled around the home pose 0, as played at that scale. Eye colours, times and sync points are
// unchanged; the copy has no "amplitude" range (it is one instance of the range).
Clip ScaleAmplitude(const Clip& clip, double scale);

// The longest clip, in seconds: duration_s must be within (0, kMaxClipDurationS]. The parser checks it, so
// `gesture lint` and every render refuse the same clips.
inline constexpr double kMaxClipDurationS = 60.0;

// Structural parsing (required fields, types, enums, ordering). `source` names the file in errors.
// Error ids (docs/animation-format.md): clip.parse, clip.missing_field, clip.type, clip.value, clip.order,
// clip.duplicate_track, clip.unknown_field.
Clip ParseClip(const nlohmann::json& document, const std::string& source);
Clip ParseClipText(const std::string& text, const std::string& source);
Clip LoadClip(const std::string& path);

// The clip as a JSON document in the format ParseClip reads (used by the library generator; round-trips).
nlohmann::json ClipToJson(const Clip& clip);

// The clip file as the shipped clips are written (animations/*.json): ClipToJson with "$schema", small objects and
// arrays on one line. Loading a shipped clip and writing it back gives the same bytes (tested), so an edit saved
// from `gesture studio` changes only the lines it touches.
std::string ClipFileText(const Clip& clip);
// That layout for any document (the library index uses it too).
std::string CompactJsonText(const nlohmann::json& document);

// Fills Track::tangents from the keys (the rule documented at Interpolation).
void ComputeTangents(Track& track);

}  // namespace gesture::animation
