// The parts of timeline.json that are read back (by the review page and the tools that join a render's plan with
// its measurement). schedule/export.h writes the whole file (docs/timeline-format.md); this is its one reader.
//
//   report::TimelineFile plan = report::ReadTimelineFile("renders/wave/timeline.json");
//   plan.gestures[0].planned_stroke_ms;
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gesture::report {

struct TimelineWord {
  int index = 0;
  std::string text;
  double start_ms = 0.0;
  double end_ms = 0.0;
};

// What a remapped clip was authored for (its metadata's emotion and bin), when the mapping plays it elsewhere.
struct TimelineAuthoredFor {
  std::string emotion;
  std::string bin;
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
  // nullopt: the clip plays in the emotion and bin it was authored for (the file has no "authored_for")
  std::optional<TimelineAuthoredFor> authored_for;
};

struct TimelineDropped {
  std::string word;
  int word_index = 0;
  double word_onset_ms = 0.0;
  std::string clip;  // "" when no clip was chosen
  std::string reason_id;
  std::string reason;
};

// The beat layer's settings, when it played (docs/timeline-format.md, "beats").
struct TimelineBeatLayer {
  double lag_ms = 0.0;  // each beat is commanded this much before its event (the beat motion's actuator lag)
  int suppressed = 0;   // events strong enough for a beat but inside an iconic gesture's window
  int too_fast = 0;     // beats dropped because, on a gesture's preparation or retraction, they exceeded a limit
};

// One beat of the beat layer: a small head/neck motion that turns on a speech event.
struct TimelineBeat {
  double time_ms = 0.0;                  // the speech event: where the robot's motion should turn
  double commanded_ms = 0.0;             // the curve's key: time_ms - the layer's lag_ms
  double amplitude = 0.0;                // the primary joint's value at the key (rad, signed)
  std::string joint;                     // the primary joint (the style's first)
  std::map<std::string, double> joints;  // every style joint's value at the key (rad, signed)
  double strength = 0.0;                 // the event's, 0..1
  std::string source;                    // "onset", "stress" or "word"
  int word_index = -1;                   // the word the event falls in; -1 in a pause
};

struct TimelineFile {
  std::string emotion;
  std::string library;  // the mapping it was scheduled with; "" when the file does not say
  double audio_end_ms = 0.0;
  std::vector<TimelineWord> words;
  std::vector<TimelineGesture> gestures;  // by start
  std::vector<TimelineDropped> dropped;
  // nullopt: the layer was off or the mapping has no beat style for the emotion ("beat_layer": null), or the
  // file was written before the beat layer
  std::optional<TimelineBeatLayer> beat_layer;
  std::vector<TimelineBeat> beats;  // by time
};

// Error "report.input" naming `file` and the field (e.g. "gestures[1].start_ms") when a required field is missing
// or has the wrong type; with the line for JSON syntax errors. Required: emotion, audio_end_ms, words[] (index,
// text, start_ms, end_ms), gestures[] (word, word_index, word_onset_ms, clip, start_ms, planned_stroke_ms,
// end_ms); optional: library, dropped[], a gesture's bin, intensity, adjustment and authored_for (an object of
// non-empty strings emotion and bin), beat_layer (an object or null) and beats[]. When present, beat_layer needs
// a finite lag_ms and a suppressed count >= 0; each beat a time_ms >= 0, a finite commanded_ms and amplitude, a
// non-empty joint, joints (an object of finite numbers that names joint), a strength in [0, 1], a source "onset",
// "stress" or "word" and a word_index >= -1.
TimelineFile TimelineFileFromJson(const nlohmann::json& doc, const std::string& file);
TimelineFile ParseTimelineFile(const std::string& text, const std::string& file);
// Error "report.read" when `path` is a folder or cannot be read; then ParseTimelineFile's errors.
TimelineFile ReadTimelineFile(const std::string& path);

}  // namespace gesture::report
