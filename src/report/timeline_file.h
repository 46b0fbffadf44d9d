// The parts of timeline.json that are read back (by the review page and the tools that join a render's plan with
// its measurement). schedule/export.h writes the whole file (docs/timeline-format.md); this is its one reader.
//
//   report::TimelineFile plan = report::ReadTimelineFile("renders/wave/timeline.json");
//   plan.gestures[0].planned_stroke_ms;
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace gesture::report {

struct TimelineWord {
  int index = 0;
  std::string text;
  double start_ms = 0.0;
  double end_ms = 0.0;
};

struct TimelineGesture {
  std::string word;
  int word_index = 0;
  double word_onset_ms = 0.0;
  std::string clip;
  std::string bin;         // intensity bin; "" when the file does not say
  double intensity = 0.0;  // 0 when the file does not say
  std::string adjustment;  // "", "shifted_to_start", "cut_by_next", "cut_at_audio_end"
  double start_ms = 0.0;
  double planned_stroke_ms = 0.0;
  double end_ms = 0.0;
};

struct TimelineDropped {
  std::string word;
  int word_index = 0;
  double word_onset_ms = 0.0;
  std::string clip;  // "" when no clip was chosen
  std::string reason_id;
  std::string reason;
};

struct TimelineFile {
  std::string emotion;
  std::string library;  // the mapping it was scheduled with; "" when the file does not say
  double audio_end_ms = 0.0;
  std::vector<TimelineWord> words;
  std::vector<TimelineGesture> gestures;  // by start
  std::vector<TimelineDropped> dropped;
};

// Error "report.input" naming `file` and the field (e.g. "gestures[1].start_ms") when a required field is missing
// or has the wrong type; with the line for JSON syntax errors. Required: emotion, audio_end_ms, words[] (index,
// text, start_ms, end_ms), gestures[] (word, word_index, word_onset_ms, clip, start_ms, planned_stroke_ms,
// end_ms); optional: library, dropped[], and a gesture's bin, intensity and adjustment.
TimelineFile TimelineFileFromJson(const nlohmann::json& doc, const std::string& file);
TimelineFile ParseTimelineFile(const std::string& text, const std::string& file);
// Error "report.read" when `path` is a folder or cannot be read; then ParseTimelineFile's errors.
TimelineFile ReadTimelineFile(const std::string& path);

}  // namespace gesture::report
