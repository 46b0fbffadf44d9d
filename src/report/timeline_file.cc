#include "report/timeline_file.h"

#include "core/error.h"
#include "core/json_reader.h"
#include "core/json_util.h"
#include "report/timing_report.h"

namespace gesture::report {
namespace {

using nlohmann::json;

constexpr const char* kInput = "report.input";

TimelineBeatLayer ReadBeatLayer(const JsonReader& r, const json& doc) {
  const json& layer = r.Object(doc, "beat_layer", "");
  TimelineBeatLayer out;
  out.lag_ms = r.Number(layer, "lag_ms", "beat_layer");
  out.suppressed = r.Integer(layer, "suppressed", "beat_layer");
  if (out.suppressed < 0) r.Fail("beat_layer.suppressed", "expected a count >= 0");
  // Files written before the velocity check have no too_fast.
  if (r.Find(layer, "too_fast")) {
    out.too_fast = r.Integer(layer, "too_fast", "beat_layer");
    if (out.too_fast < 0) r.Fail("beat_layer.too_fast", "expected a count >= 0");
  }
  return out;
}

TimelineAuthoredFor ReadAuthoredFor(const JsonReader& r, const json& g, const std::string& path) {
  const std::string at = JsonField(path, "authored_for");
  const json& a = r.Object(g, "authored_for", path);
  TimelineAuthoredFor out{r.String(a, "emotion", at), r.String(a, "bin", at)};
  if (out.emotion.empty() || out.bin.empty()) r.Fail(at, "expected a non-empty emotion and bin");
  return out;
}

TimelineBeat ReadBeat(const JsonReader& r, const json& b, const std::string& path) {
  TimelineBeat out;
  out.time_ms = r.Number(b, "time_ms", path);
  if (out.time_ms < 0.0) r.Fail(JsonField(path, "time_ms"), "expected a time >= 0");
  out.commanded_ms = r.Number(b, "commanded_ms", path);
  out.amplitude = r.Number(b, "amplitude", path);
  out.joint = r.String(b, "joint", path);
  if (out.joint.empty()) r.Fail(JsonField(path, "joint"), "expected a joint name, got an empty string");
  const std::string joints_path = JsonField(path, "joints");
  const json& joints = r.Object(b, "joints", path);
  for (const auto& [name, value] : joints.items()) {
    if (name.empty()) r.Fail(joints_path, "expected joint names, got an empty one");
    out.joints[name] = r.Number(joints, name, joints_path);
  }
  if (!out.joints.contains(out.joint)) r.Fail(joints_path, "has no value for the beat's joint \"" + out.joint + "\"");
  out.strength = r.Number(b, "strength", path);
  if (!(out.strength >= 0.0 && out.strength <= 1.0))
    r.Fail(JsonField(path, "strength"), "expected a strength in [0, 1]");
  out.source = r.String(b, "source", path);
  if (out.source != "onset" && out.source != "stress" && out.source != "word")
    r.Fail(JsonField(path, "source"), "expected \"onset\", \"stress\" or \"word\", got \"" + out.source + "\"");
  out.word_index = r.Integer(b, "word_index", path);
  if (out.word_index < -1) r.Fail(JsonField(path, "word_index"), "expected a word index >= -1 (-1: in a pause)");
  return out;
}

}  // namespace

TimelineFile TimelineFileFromJson(const json& doc, const std::string& file) {
  const JsonReader r(file, kInput);
  if (!doc.is_object()) r.Fail("", "expected a timeline.json object with \"words\" and \"gestures\"");
  TimelineFile out;
  out.emotion = r.String(doc, "emotion", "");
  out.library = r.OptionalString(doc, "library", "");
  out.audio_end_ms = r.Number(doc, "audio_end_ms", "");

  const json& words = r.Array(doc, "words", "");
  for (size_t i = 0; i < words.size(); ++i) {
    const std::string path = JsonField("words", i);
    TimelineWord w;
    w.index = r.Integer(words[i], "index", path);
    w.text = r.String(words[i], "text", path);
    w.start_ms = r.Number(words[i], "start_ms", path);
    w.end_ms = r.Number(words[i], "end_ms", path);
    out.words.push_back(std::move(w));
  }

  const json& gestures = r.Array(doc, "gestures", "");
  for (size_t i = 0; i < gestures.size(); ++i) {
    const std::string path = JsonField("gestures", i);
    const json& g = gestures[i];
    TimelineGesture t;
    t.word = r.String(g, "word", path);
    t.word_index = r.Integer(g, "word_index", path);
    t.word_onset_ms = r.Number(g, "word_onset_ms", path);
    t.clip = r.String(g, "clip", path);
    t.bin = r.OptionalString(g, "bin", path);
    t.intensity = r.OptionalNumber(g, "intensity", path).value_or(0.0);
    t.adjustment = r.OptionalString(g, "adjustment", path);
    t.start_ms = r.Number(g, "start_ms", path);
    t.planned_stroke_ms = r.Number(g, "planned_stroke_ms", path);
    t.end_ms = r.Number(g, "end_ms", path);
    if (r.Find(g, "authored_for")) t.authored_for = ReadAuthoredFor(r, g, path);
    out.gestures.push_back(std::move(t));
  }

  if (doc.contains("dropped")) {
    const json& dropped = r.Array(doc, "dropped", "");
    for (size_t i = 0; i < dropped.size(); ++i) {
      const std::string path = JsonField("dropped", i);
      TimelineDropped d;
      d.word = r.String(dropped[i], "word", path);
      d.word_index = r.Integer(dropped[i], "word_index", path);
      d.word_onset_ms = r.Number(dropped[i], "word_onset_ms", path);
      d.clip = r.OptionalString(dropped[i], "clip", path);
      d.reason_id = r.OptionalString(dropped[i], "reason_id", path);
      d.reason = r.OptionalString(dropped[i], "reason", path);
      out.dropped.push_back(std::move(d));
    }
  }

  // Files written before the beat layer have neither key.
  if (r.Find(doc, "beat_layer") != nullptr) out.beat_layer = ReadBeatLayer(r, doc);
  if (doc.contains("beats")) {
    const json& beats = r.Array(doc, "beats", "");
    for (size_t i = 0; i < beats.size(); ++i) out.beats.push_back(ReadBeat(r, beats[i], JsonField("beats", i)));
  }
  return out;
}

TimelineFile ParseTimelineFile(const std::string& text, const std::string& file) {
  return TimelineFileFromJson(ParseJsonText(text, file, kInput), file);
}

TimelineFile ReadTimelineFile(const std::string& path) {
  return ParseTimelineFile(ReadReportFile(path, "timeline"), path);
}

}  // namespace gesture::report
