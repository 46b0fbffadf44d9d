// What the review page and timeline.png show, read from a render folder's JSON files (words.json,
// timeline.json, timing.json, prediction.json) or from their parsed contents. GL-free: a render folder can be
// reviewed on any machine, and `gesture render` builds the page from the files it has just written.
//
//   gesture::review::ReviewData data = gesture::review::LoadRenderFolder("renders/demo");
//   data.gestures[0].sim_stroke_ms;   // measured stroke of the first gesture (timing.json)
//   data.gestures[0].lane;            // row of the gesture track it is drawn in
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "report/timeline_file.h"
#include "report/timing_report.h"

namespace gesture::review {

using ReviewWord = report::TimelineWord;
using ReviewDropped = report::TimelineDropped;
using ReviewBeat = report::TimelineBeat;

// One kept gesture: the plan (timeline.json) joined with its measurement (timing.json).
struct ReviewGesture : report::TimelineGesture {
  std::optional<double> sim_stroke_ms;    // null when timing.json has no measurement for it
  std::optional<double> delta_ms;         // sim_stroke_ms - word_onset_ms
  std::optional<double> frame_stroke_ms;  // null without video frames
  std::string band;                       // "tight", "lenient", "miss", or "" when not measured
  int lane = 0;                           // gesture-track row, so that overlapping bars do not cover each other

  // Where the page seeks to and the still marks as "measured": the frame stroke when frames were measured,
  // else the simulated one, else the plan.
  double ReviewStrokeMs() const { return frame_stroke_ms.value_or(sim_stroke_ms.value_or(planned_stroke_ms)); }
};

struct ReviewData {
  std::string text;  // the utterance
  std::string emotion;
  std::string predictor;      // prediction.json "model" ("" when unknown)
  std::string mapping;        // library name (or its path, when no name was given)
  std::string speech_source;  // words.json "source"
  double duration_ms = 0.0;   // audio length: the time axis runs from 0 to here
  std::string video;          // file name of the video beside the page ("video.mp4"), "" when none was rendered
  std::vector<ReviewWord> words;
  std::vector<ReviewGesture> gestures;  // timeline order (by start)
  std::vector<ReviewDropped> dropped;
  std::optional<report::TimelineBeatLayer> beat_layer;  // timeline.json's; nullopt: no beat layer played
  std::vector<ReviewBeat> beats;                        // by time
  report::TimingSummary summary;                        // timing.json's summary
  report::BandLimits bands;                             // the bands the report was judged by
  std::optional<report::VideoCheck> video_check;        // timing.json's "video": the delivered video read back
  int lanes = 1;                                        // rows of the gesture track (max lane + 1)

  // The timeline has a beat lane when the beat layer played (even if it chose no beat); renders without one
  // (--no-beats, no beat style, made before the layer) look as they did before it.
  bool HasBeatLane() const { return beat_layer.has_value() || !beats.empty(); }
};

// The parsed files of one render; `prediction` and `words` may be null (the page then says "unknown" and takes
// text and duration from the timeline). `*_name` are the file names errors refer to.
struct RenderJson {
  nlohmann::json words;       // words.json
  nlohmann::json timeline;    // timeline.json (required)
  nlohmann::json timing;      // timing.json (required)
  nlohmann::json prediction;  // prediction.json
  std::string words_name = "words.json";
  std::string timeline_name = "timeline.json";
  std::string timing_name = "timing.json";
  std::string prediction_name = "prediction.json";
};

struct ReviewParams {
  std::string mapping;  // shown as the mapping; "" takes timeline.json's "library" path
  std::string video;    // video file name beside the page; "" none
};

// Joins the files into ReviewData and assigns lanes. timeline.json and timing.json are read by their owner
// (src/report: Error "report.input" naming file and field); words.json and prediction.json only for the page's
// labels (Error "review.input" when a label field has the wrong type). "review.mismatch": timing.json's gestures
// are not the timeline's.
ReviewData ReviewDataFromJson(const RenderJson& json, const ReviewParams& params = {});

struct LoadParams {
  std::string mapping;  // as ReviewParams::mapping
};
// Reads DIR/{words,timeline,timing,prediction}.json (words and prediction optional); the video is "video.mp4"
// when DIR holds one. Throws Error "io.read" (no timeline.json/timing.json), "report.input" (JSON syntax of
// timeline.json or timing.json, with the line), "review.input" (that of words.json or prediction.json), and
// ReviewDataFromJson's errors.
ReviewData LoadRenderFolder(const std::string& dir, const LoadParams& params = {});

// Lane assignment: each gesture takes the lowest lane whose previous bar has ended at its start. Returns the
// number of lanes (at least 1).
int AssignLanes(std::vector<ReviewGesture>& gestures);

// Per word of data.words: whether a kept gesture names its index (the word track's shading). O((w + g) log g).
std::vector<bool> WordsWithGesture(const ReviewData& data);

// The first word of `words` with this index, nullptr when none: a lookup built once, so that naming the word of
// every beat of a long utterance stays O(log w) a beat.
class WordByIndex {
 public:
  explicit WordByIndex(const std::vector<ReviewWord>& words);
  const ReviewWord* Find(int index) const;

 private:
  std::vector<std::pair<int, const ReviewWord*>> sorted_;  // by index, the first word of each index
};

}  // namespace gesture::review
