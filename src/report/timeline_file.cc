#include "report/timeline_file.h"

#include "core/error.h"
#include "core/json_reader.h"
#include "core/json_util.h"
#include "report/timing_report.h"

namespace gesture::report {
namespace {

using nlohmann::json;

constexpr const char* kInput = "report.input";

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
  return out;
}

TimelineFile ParseTimelineFile(const std::string& text, const std::string& file) {
  return TimelineFileFromJson(ParseJsonText(text, file, kInput), file);
}

TimelineFile ReadTimelineFile(const std::string& path) {
  return ParseTimelineFile(ReadReportFile(path, "timeline"), path);
}

}  // namespace gesture::report
