#include "animation/clip.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/emotion.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/format.h"
#include "core/json_util.h"

namespace gesture::animation {

using nlohmann::json;

std::string_view InterpolationName(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::kLinear: return "linear";
    case Interpolation::kCubic: return "cubic";
    case Interpolation::kStep: return "step";
  }
  return "linear";
}

// ---- curves -------------------------------------------------------------------------------------------------

void ComputeTangents(Track& track) {
  const auto& k = track.keys;
  track.tangents.assign(k.size(), 0.0);
  for (size_t i = 1; i + 1 < k.size(); ++i) {
    const double before = k[i].value - k[i - 1].value;
    const double after = k[i + 1].value - k[i].value;
    // Extremum or plateau: zero slope, so the curve does not overshoot and peaks exactly at the key.
    if (before * after <= 0.0) continue;
    const double catmull_rom = (k[i + 1].value - k[i - 1].value) / (k[i + 1].time_s - k[i - 1].time_s);
    // Fritsch-Carlson limit: |m| <= 3 * the smaller neighbouring secant keeps both segments monotone.
    const double secant_before = std::abs(before / (k[i].time_s - k[i - 1].time_s));
    const double secant_after = std::abs(after / (k[i + 1].time_s - k[i].time_s));
    const double limit = 3.0 * std::min(secant_before, secant_after);
    track.tangents[i] = std::clamp(catmull_rom, -limit, limit);
  }
}

size_t Track::SegmentAt(double time_s) const {
  if (keys.empty()) return 0;
  auto it = std::upper_bound(keys.begin(), keys.end(), time_s, [](double t, const Key& key) { return t < key.time_s; });
  if (it == keys.begin()) return 0;
  return static_cast<size_t>(it - keys.begin()) - 1;
}

double Track::ValueAt(double time_s) const {
  if (keys.empty()) return 0.0;
  if (time_s <= keys.front().time_s) return keys.front().value;
  if (time_s >= keys.back().time_s) return keys.back().value;
  const size_t i = SegmentAt(time_s);
  const Key& a = keys[i];
  const Key& b = keys[i + 1];
  const double h = b.time_s - a.time_s;
  const double s = (time_s - a.time_s) / h;
  switch (a.interpolation) {
    case Interpolation::kStep: return a.value;
    case Interpolation::kLinear: return a.value + (b.value - a.value) * s;
    case Interpolation::kCubic: {
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
      const double m0 = tangents.empty() ? 0.0 : tangents[i];
      const double m1 = tangents.empty() ? 0.0 : tangents[i + 1];
      return h00 * a.value + h10 * h * m0 + h01 * b.value + h11 * h * m1;
    }
  }
  return a.value;
}

double Track::VelocityAt(double time_s) const {
  if (keys.size() < 2 || time_s < keys.front().time_s || time_s >= keys.back().time_s) return 0.0;
  const size_t i = SegmentAt(time_s);
  const Key& a = keys[i];
  const Key& b = keys[i + 1];
  const double h = b.time_s - a.time_s;
  const double s = (time_s - a.time_s) / h;
  switch (a.interpolation) {
    case Interpolation::kStep: return 0.0;
    case Interpolation::kLinear: return (b.value - a.value) / h;
    case Interpolation::kCubic: {
      const double s2 = s * s;
      const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
      const double m0 = tangents.empty() ? 0.0 : tangents[i];
      const double m1 = tangents.empty() ? 0.0 : tangents[i + 1];
      return (d00 * a.value + d01 * b.value) / h + d10 * m0 + d11 * m1;
    }
  }
  return 0.0;
}

// ---- clip ---------------------------------------------------------------------------------------------------

Clip::Clip(std::string name, std::string source, double duration_s, bool loop, std::string stroke_joint,
           SyncPoints sync, std::vector<Track> tracks, std::vector<EyeKey> eye_keys, ClipMetadata metadata,
           std::optional<AmplitudeRange> amplitude)
    : name_(std::move(name)),
      source_(std::move(source)),
      duration_s_(duration_s),
      loop_(loop),
      stroke_joint_(std::move(stroke_joint)),
      sync_(sync),
      tracks_(std::move(tracks)),
      eye_keys_(std::move(eye_keys)),
      metadata_(std::move(metadata)),
      amplitude_(amplitude) {
  for (auto& track : tracks_) ComputeTangents(track);
}

double Clip::MaxAmplitudeScale() const {
  return amplitude_ ? std::max(amplitude_->at_bin_min, amplitude_->at_bin_max) : 1.0;
}

Clip ScaleAmplitude(const Clip& clip, double scale) {
  std::vector<Track> tracks = clip.tracks();
  for (Track& track : tracks)
    for (Key& key : track.keys) key.value *= scale;
  return Clip(clip.name(), clip.source(), clip.duration_s(), clip.loop(), clip.stroke_joint(), clip.sync(),
              std::move(tracks), clip.eye_keys(), clip.metadata(), std::nullopt);
}

int Clip::TrackIndex(const std::string& joint) const {
  for (size_t i = 0; i < tracks_.size(); ++i)
    if (tracks_[i].joint == joint) return static_cast<int>(i);
  return -1;
}

int Clip::StrokeDirection() const {
  const int track = TrackIndex(stroke_joint_);
  if (track < 0) return 0;
  const Track& t = tracks_[static_cast<size_t>(track)];
  const double rise = t.ValueAt(sync_.stroke) - t.ValueAt(0.0);
  return rise > 0.0 ? 1 : (rise < 0.0 ? -1 : 0);
}

double Clip::LocalTime(double time_s) const {
  if (loop_ && duration_s_ > 0.0) {
    double t = std::fmod(time_s, duration_s_);
    return t < 0.0 ? t + duration_s_ : t;
  }
  return std::clamp(time_s, 0.0, duration_s_);
}

ClipSample Clip::Sample(double time_s) const {
  ClipSample out;
  Sample(time_s, out);
  return out;
}

void Clip::Sample(double time_s, ClipSample& out) const {
  const double t = LocalTime(time_s);
  out.values.resize(tracks_.size());
  for (size_t i = 0; i < tracks_.size(); ++i) out.values[i] = tracks_[i].ValueAt(t);
  out.eyes = EyesAt(time_s);
}

static Rgb Lerp(const Rgb& a, const Rgb& b, double s) {
  return {a.r + (b.r - a.r) * s, a.g + (b.g - a.g) * s, a.b + (b.b - a.b) * s};
}

std::optional<EyeColors> Clip::EyesAt(double time_s) const {
  if (eye_keys_.empty()) return std::nullopt;
  const double t = LocalTime(time_s);
  if (t <= eye_keys_.front().time_s) return eye_keys_.front().colors;
  if (t >= eye_keys_.back().time_s) return eye_keys_.back().colors;
  auto it = std::upper_bound(eye_keys_.begin(), eye_keys_.end(), t,
                             [](double x, const EyeKey& key) { return x < key.time_s; });
  const EyeKey& b = *it;
  const EyeKey& a = *(it - 1);
  if (a.interpolation == Interpolation::kStep) return a.colors;
  const double s = (t - a.time_s) / (b.time_s - a.time_s);
  return EyeColors{Lerp(a.colors.left, b.colors.left, s), Lerp(a.colors.right, b.colors.right, s)};
}

// ---- parsing ------------------------------------------------------------------------------------------------

namespace {

constexpr const char* kClipFormat = "gesture-clip/1";

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& id, const std::string& field, const std::string& message) const {
    throw Error(id, message, {.file = source_, .field = field});
  }

  static std::string TypeName(const json& v) { return v.type_name(); }

  const json& Require(const json& object, const std::string& path, const char* key) const {
    auto it = object.find(key);
    if (it == object.end()) Fail("clip.missing_field", Join(path, key), "required field is missing");
    return *it;
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  void CheckKeys(const json& object, const std::string& path, std::initializer_list<const char*> allowed) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        Fail("clip.unknown_field", Join(path, it.key()), "unknown field (expected one of: " + list + ")");
      }
    }
  }

  const json& Object(const json& v, const std::string& field) const {
    if (!v.is_object()) Fail("clip.type", field, "expected an object, got " + TypeName(v));
    return v;
  }
  const json& Array(const json& v, const std::string& field) const {
    if (!v.is_array()) Fail("clip.type", field, "expected an array, got " + TypeName(v));
    return v;
  }
  double Number(const json& v, const std::string& field) const {
    if (!v.is_number()) Fail("clip.type", field, "expected a number, got " + TypeName(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail("clip.value", field, "expected a finite number");
    return d;
  }
  std::string String(const json& v, const std::string& field) const {
    if (!v.is_string()) Fail("clip.type", field, "expected a string, got " + TypeName(v));
    return v.get<std::string>();
  }
  bool Bool(const json& v, const std::string& field) const {
    if (!v.is_boolean()) Fail("clip.type", field, "expected true or false, got " + TypeName(v));
    return v.get<bool>();
  }
  Interpolation Interp(const json& v, const std::string& field) const {
    const std::string s = String(v, field);
    if (s == "linear") return Interpolation::kLinear;
    if (s == "cubic") return Interpolation::kCubic;
    if (s == "step") return Interpolation::kStep;
    Fail("clip.value", field, "unknown interpolation '" + s + "' (expected linear, cubic or step)");
  }
  Rgb Color(const json& v, const std::string& field) const {
    Array(v, field);
    if (v.size() != 3) Fail("clip.value", field, "expected [r, g, b] with 3 numbers in 0..1");
    double c[3];
    for (int i = 0; i < 3; ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      c[i] = Number(v[i], f);
      if (c[i] < 0.0 || c[i] > 1.0) Fail("clip.value", f, "colour component " + FormatNumber(c[i]) + " outside 0..1");
    }
    return {c[0], c[1], c[2]};
  }

  Clip Parse(const json& doc) const {
    Object(doc, "(document)");
    CheckKeys(doc, "",
              {"$schema", "format", "name", "duration_s", "loop", "stroke_joint", "sync", "tracks", "eyes", "metadata",
               "amplitude"});
    const std::string format = String(Require(doc, "", "format"), "format");
    if (format != kClipFormat)
      Fail("clip.value", "format", "unsupported format '" + format + "' (expected '" + kClipFormat + "')");
    const std::string name = String(Require(doc, "", "name"), "name");
    if (name.empty()) Fail("clip.value", "name", "clip name must not be empty");
    const double duration = Number(Require(doc, "", "duration_s"), "duration_s");
    if (duration <= 0.0 || duration > kMaxClipDurationS)
      Fail("clip.value", "duration_s",
           "duration " + FormatNumber(duration) + " must be > 0 and at most " + FormatNumber(kMaxClipDurationS) + " s");
    const bool loop = doc.contains("loop") ? Bool(doc["loop"], "loop") : false;
    const std::string stroke_joint = String(Require(doc, "", "stroke_joint"), "stroke_joint");

    // sync points
    const json& sync_json = Object(Require(doc, "", "sync"), "sync");
    CheckKeys(sync_json, "sync", {"start", "ready", "stroke", "relax", "end"});
    SyncPoints sync;
    const char* names[5] = {"start", "ready", "stroke", "relax", "end"};
    double* slots[5] = {&sync.start, &sync.ready, &sync.stroke, &sync.relax, &sync.end};
    for (int i = 0; i < 5; ++i) {
      const std::string f = std::string("sync.") + names[i];
      *slots[i] = Number(Require(sync_json, "sync", names[i]), f);
      if (*slots[i] < 0.0 || *slots[i] > duration)
        Fail("clip.value", f,
             "sync point " + FormatNumber(*slots[i]) + " s outside the clip [0, " + FormatNumber(duration) + "]");
      if (i > 0 && *slots[i] < *slots[i - 1])
        Fail("clip.order", f,
             std::string("sync points must be ordered start <= ready <= stroke <= relax <= end; ") + names[i] + " " +
                 FormatNumber(*slots[i]) + " < " + names[i - 1] + " " + FormatNumber(*slots[i - 1]));
    }

    // tracks
    const json& tracks_json = Array(Require(doc, "", "tracks"), "tracks");
    if (tracks_json.empty()) Fail("clip.value", "tracks", "a clip needs at least one track");
    std::vector<Track> tracks;
    std::set<std::string> seen;
    for (size_t ti = 0; ti < tracks_json.size(); ++ti) {
      const std::string tp = "tracks[" + std::to_string(ti) + "]";
      const json& tj = Object(tracks_json[ti], tp);
      CheckKeys(tj, tp, {"joint", "keys"});
      Track track;
      track.joint = String(Require(tj, tp, "joint"), tp + ".joint");
      if (!seen.insert(track.joint).second)
        Fail("clip.duplicate_track", tp + ".joint", "joint '" + track.joint + "' has more than one track");
      const json& keys_json = Array(Require(tj, tp, "keys"), tp + ".keys");
      if (keys_json.empty()) Fail("clip.value", tp + ".keys", "a track needs at least one key");
      for (size_t ki = 0; ki < keys_json.size(); ++ki) {
        const std::string kp = tp + ".keys[" + std::to_string(ki) + "]";
        const json& kj = Object(keys_json[ki], kp);
        CheckKeys(kj, kp, {"time_s", "value", "interpolation"});
        Key key;
        key.time_s = Number(Require(kj, kp, "time_s"), kp + ".time_s");
        key.value = Number(Require(kj, kp, "value"), kp + ".value");
        if (kj.contains("interpolation")) key.interpolation = Interp(kj["interpolation"], kp + ".interpolation");
        if (key.time_s < 0.0 || key.time_s > duration)
          Fail("clip.value", kp + ".time_s",
               "key time " + FormatNumber(key.time_s) + " s outside the clip [0, " + FormatNumber(duration) + "]");
        if (ki > 0 && key.time_s <= track.keys.back().time_s)
          Fail("clip.order", kp + ".time_s",
               "key times must increase strictly; " + FormatNumber(key.time_s) + " after " +
                   FormatNumber(track.keys.back().time_s));
        track.keys.push_back(key);
      }
      tracks.push_back(std::move(track));
    }
    if (!seen.count(stroke_joint))
      Fail("clip.value", "stroke_joint", "stroke joint '" + stroke_joint + "' has no track in this clip");

    // eyes
    std::vector<EyeKey> eye_keys;
    if (doc.contains("eyes")) {
      const json& eyes_json = Array(doc["eyes"], "eyes");
      for (size_t ei = 0; ei < eyes_json.size(); ++ei) {
        const std::string ep = "eyes[" + std::to_string(ei) + "]";
        const json& ej = Object(eyes_json[ei], ep);
        CheckKeys(ej, ep, {"time_s", "rgb", "left", "right", "interpolation"});
        EyeKey key;
        key.time_s = Number(Require(ej, ep, "time_s"), ep + ".time_s");
        if (key.time_s < 0.0 || key.time_s > duration)
          Fail("clip.value", ep + ".time_s",
               "key time " + FormatNumber(key.time_s) + " s outside the clip [0, " + FormatNumber(duration) + "]");
        if (ei > 0 && key.time_s <= eye_keys.back().time_s)
          Fail("clip.order", ep + ".time_s",
               "key times must increase strictly; " + FormatNumber(key.time_s) + " after " +
                   FormatNumber(eye_keys.back().time_s));
        const bool has_both = ej.contains("rgb");
        const bool has_left = ej.contains("left"), has_right = ej.contains("right");
        if (has_both && (has_left || has_right))
          Fail("clip.value", ep, "give either 'rgb' (both eyes) or 'left' and 'right', not both");
        if (has_both) {
          key.colors.left = key.colors.right = Color(ej["rgb"], ep + ".rgb");
        } else if (has_left && has_right) {
          key.colors.left = Color(ej["left"], ep + ".left");
          key.colors.right = Color(ej["right"], ep + ".right");
        } else {
          Fail("clip.missing_field",
               ep + (has_left    ? ".right"
                     : has_right ? ".left"
                                 : ".rgb"),
               "an eye key needs 'rgb' or both 'left' and 'right'");
        }
        if (ej.contains("interpolation")) key.interpolation = Interp(ej["interpolation"], ep + ".interpolation");
        eye_keys.push_back(key);
      }
    }

    // metadata
    const json& meta_json = Object(Require(doc, "", "metadata"), "metadata");
    CheckKeys(meta_json, "metadata", {"emotion", "intensity_bin", "author", "notes"});
    ClipMetadata meta;
    if (meta_json.contains("emotion")) {
      const std::string e = String(meta_json["emotion"], "metadata.emotion");
      try {
        meta.emotion = std::string(EmotionName(ParseEmotion(e)));
      } catch (const Error& err) {
        Fail("clip.value", "metadata.emotion", err.message());
      }
    }
    if (meta_json.contains("intensity_bin"))
      meta.intensity_bin = String(meta_json["intensity_bin"], "metadata.intensity_bin");
    if (meta_json.contains("author")) meta.author = String(meta_json["author"], "metadata.author");
    if (meta_json.contains("notes")) meta.notes = String(meta_json["notes"], "metadata.notes");

    // continuous intensity
    std::optional<AmplitudeRange> amplitude;
    if (doc.contains("amplitude")) {
      const json& aj = Object(doc["amplitude"], "amplitude");
      CheckKeys(aj, "amplitude", {"at_bin_min", "at_bin_max"});
      AmplitudeRange a;
      a.at_bin_min = Number(Require(aj, "amplitude", "at_bin_min"), "amplitude.at_bin_min");
      a.at_bin_max = Number(Require(aj, "amplitude", "at_bin_max"), "amplitude.at_bin_max");
      for (const auto& [value, f] :
           {std::pair{a.at_bin_min, "amplitude.at_bin_min"}, {a.at_bin_max, "amplitude.at_bin_max"}})
        if (!(value > 0.0)) Fail("clip.value", f, "amplitude scale " + FormatNumber(value) + " must be > 0");
      if (a.at_bin_min > a.at_bin_max)
        Fail("clip.order", "amplitude.at_bin_max",
             "at_bin_max " + FormatNumber(a.at_bin_max) + " is below at_bin_min " + FormatNumber(a.at_bin_min) +
                 " (a stronger intensity must not give a smaller motion)");
      if (loop) Fail("clip.value", "amplitude", "a looping clip (the idle layer) is not scaled; remove \"amplitude\"");
      amplitude = a;
    }

    return Clip(name, source_, duration, loop, stroke_joint, sync, std::move(tracks), std::move(eye_keys),
                std::move(meta), amplitude);
  }

 private:
  std::string source_;
};

}  // namespace

Clip ParseClip(const json& document, const std::string& source) { return Parser(source).Parse(document); }

Clip ParseClipText(const std::string& text, const std::string& source) {
  // ParseJsonText also turns nlohmann's number overflow (1e999, found by tests/fuzz) into clip.parse
  return ParseClip(ParseJsonText(text, source, "clip.parse"), source);
}

Clip LoadClip(const std::string& path) { return ParseClipText(ReadFile(path), path); }

static json ColorJson(const Rgb& c) { return json::array({c.r, c.g, c.b}); }

json ClipToJson(const Clip& clip) {
  json doc = json::object();
  doc["format"] = kClipFormat;
  doc["name"] = clip.name();
  doc["duration_s"] = clip.duration_s();
  if (clip.loop()) doc["loop"] = true;
  doc["stroke_joint"] = clip.stroke_joint();
  const SyncPoints& s = clip.sync();
  doc["sync"] = {{"start", s.start}, {"ready", s.ready}, {"stroke", s.stroke}, {"relax", s.relax}, {"end", s.end}};
  json tracks = json::array();
  for (const Track& track : clip.tracks()) {
    json keys = json::array();
    for (const Key& k : track.keys)
      keys.push_back({{"time_s", k.time_s},
                      {"value", k.value},
                      {"interpolation", std::string(InterpolationName(k.interpolation))}});
    tracks.push_back({{"joint", track.joint}, {"keys", keys}});
  }
  doc["tracks"] = tracks;
  if (!clip.eye_keys().empty()) {
    json eyes = json::array();
    for (const EyeKey& k : clip.eye_keys()) {
      json e = {{"time_s", k.time_s}};
      const Rgb& l = k.colors.left;
      const Rgb& r = k.colors.right;
      if (l.r == r.r && l.g == r.g && l.b == r.b) {
        e["rgb"] = ColorJson(l);
      } else {
        e["left"] = ColorJson(l);
        e["right"] = ColorJson(r);
      }
      e["interpolation"] = std::string(InterpolationName(k.interpolation));
      eyes.push_back(e);
    }
    doc["eyes"] = eyes;
  }
  json meta = json::object();
  const ClipMetadata& m = clip.metadata();
  if (!m.emotion.empty()) meta["emotion"] = m.emotion;
  if (!m.intensity_bin.empty()) meta["intensity_bin"] = m.intensity_bin;
  if (!m.author.empty()) meta["author"] = m.author;
  if (!m.notes.empty()) meta["notes"] = m.notes;
  doc["metadata"] = meta;
  if (const auto& a = clip.amplitude())
    doc["amplitude"] = {{"at_bin_min", a->at_bin_min}, {"at_bin_max", a->at_bin_max}};
  return doc;
}

namespace {

// Pretty JSON that keeps small objects and arrays (keys, colours) on one line, so clips stay readable.
void WriteCompact(const json& v, int indent, std::string& out) {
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
    WriteCompact(*it, indent + 2, out);
  }
  out.append("\n").append(static_cast<size_t>(indent), ' ').append(v.is_object() ? "}" : "]");
}

}  // namespace

std::string CompactJsonText(const json& document) {
  std::string out;
  WriteCompact(document, 0, out);
  return out + "\n";
}

std::string ClipFileText(const Clip& clip) {
  json doc = ClipToJson(clip);
  doc["$schema"] = "clip.schema.json";
  return CompactJsonText(doc);
}

}  // namespace gesture::animation
