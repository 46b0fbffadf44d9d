// Module schedule: predictions + word timings + library -> Timeline, its sampler, overrides, JSON/BML/WebVTT.
// Scheduling: per-word predictions + word timings + emotion + animation library -> a Timeline of gestures whose
// strokes land at word onset + lead, and a sampler that gives joint targets for every control step.
// Rules (stroke alignment, overlaps, start/end of audio, idle and beat layers): docs/scheduling.md.
//
// Usage:
//   gesture::schedule::Timeline timeline =
//       gesture::schedule::BuildTimeline(predictions, timings, gesture::Emotion::kJoy, library, {.lead_ms = -80});
//   gesture::schedule::TimelineSample pose;
//   for (double t = 0; t < timeline.duration_s(); t += dt) {
//     timeline.Sample(t, pose);  // pose.positions[i] is the target of timeline.joint_names()[i]; pose.eyes
//   }
// Timeline is immutable once built; Sample() is const, thread-safe and allocation-free after the first call.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "animation/clip.h"
#include "animation/library.h"
#include "core/emotion.h"
#include "core/types.h"
#include "report/bands.h"
#include "schedule/beat_layer.h"
#include "schedule/span_index.h"
#include "text/markup.h"

namespace gesture::schedule {

struct ScheduleParams {
  double lead_ms = -80.0;   // planned stroke - word onset; must lie in the tight band [-160, 0]
  double blend_ms = 150.0;  // shortest fade-out of a gesture that is cut (by the next one or the audio end)
  // A fade is lengthened so that fading alone moves no joint faster than this fraction of its velocity limit.
  double fade_speed_fraction = 0.5;
  double idle_weight = 1.0;    // the idle clip is added to every pose with this weight
  double audio_end_ms = -1.0;  // end of the audio; < 0 means the end of the last word
  // Clip name -> how much later than commanded the robot's stroke happens (actuator tracking lag, measured by
  // check::CalibrateStrokeLag). Such a clip is started that much earlier, so that the stroke the robot really
  // makes lands at onset + lead. Clips not listed get 0 (a realizer without a robot model).
  std::map<std::string, double> stroke_lag_ms;
  // Author overrides from the text's marks (text::ParseMarkup, docs/markup.md), at most one per word: force or
  // suppress a gesture, pick its clip or bin, or give the word its own lead. A forced gesture wins every overlap
  // with an unforced one (docs/scheduling.md "Markup overrides").
  std::vector<text::WordOverride> overrides;
  // Co-articulation (docs/scheduling.md, rules 3 and 5): a gesture whose preparation overlaps the previous
  // gesture goes from that gesture's stroke straight into its own stroke instead of being dropped; a gesture
  // too close to the audio start enters part-way through its preparation. Either is kept only when the blended
  // targets stay within velocity_fraction x each joint's velocity limit and its stroke is still the peak of
  // its stroke joint; otherwise the rules without co-articulation apply (drop the weaker, or drop before the start).
  bool coarticulate = true;
  double velocity_fraction = 1.0;   // share of the URDF velocity limit a blended transition may use
  double stroke_visible_ms = 20.0;  // the blended stroke joint must peak within this of the commanded stroke
  // Word index -> why its gesture cannot be played: it is dropped (stroke_unreachable) with that reason. The
  // pipeline fills it when the simulated robot misses the tight band on a blend (pipeline::BuildVerifiedTimeline).
  std::map<int, std::string> unreachable_words;
  // The beat layer (docs/scheduling.md "Beat layer"): the speech's beat events (beats::DetectBeatEvents) and the
  // emotion's beat style from the library. Off when `beats` is false, the events are empty or the library has no
  // style for the emotion.
  bool beats = true;
  std::vector<BeatEvent> beat_events;
  double beat_lag_ms = 0.0;  // BeatLayerParams::lag_ms
};

// Why a gesture is not in the timeline (DroppedGesture::reason_id); stable strings, see docs/scheduling.md.
inline constexpr const char* kDropBeforeStart = "before_audio_start";  // stroke cannot reach the tight band from t=0
inline constexpr const char* kDropOverlap = "overlap_weaker";          // lost an overlap to a stronger gesture
inline constexpr const char* kDropAfterEnd = "after_audio_end";        // no room to stroke and settle before the end
// Co-articulation was tried and the blend would exceed a velocity limit or hide the stroke.
inline constexpr const char* kDropUnreachable = "stroke_unreachable";

// How a kept gesture differs from its plan (ScheduledGesture::adjustment).
inline constexpr const char* kAdjustNone = "";
inline constexpr const char* kAdjustShifted = "shifted_to_start";     // started at 0, stroke later than planned
inline constexpr const char* kAdjustCutByNext = "cut_by_next";        // faded out when the next gesture starts
inline constexpr const char* kAdjustCutAtEnd = "cut_at_audio_end";    // faded out to be home at the audio end
inline constexpr const char* kAdjustCoarticulated = "coarticulated";  // entered from the previous gesture's stroke
inline constexpr const char* kAdjustBlendedIntoNext = "blended_into_next";  // faded into the next gesture's stroke
inline constexpr const char* kAdjustEnteredLate = "entered_late";  // started at 0 part-way into its preparation

struct ScheduledGesture {
  std::string word;
  int word_index = 0;
  double word_onset_ms = 0.0;
  double intensity = 0.0;
  std::string bin;   // intensity bin name
  std::string clip;  // clip name
  // Set when the library lists the clip under this emotion and bin although its metadata names another slot
  // (animation::Library::RemapOf; timeline.json's "authored_for").
  std::optional<animation::ClipRemap> remap;
  // Joint values of the clip are multiplied by this (animation::AmplitudeScale: follows the intensity inside its
  // bin; 1 for a clip without "amplitude").
  double amplitude = 1.0;
  double start_ms = 0.0;           // clip time 0 is placed here
  double planned_stroke_ms = 0.0;  // where the robot's stroke should land: start_ms + clip stroke + stroke_lag_ms
  double stroke_lag_ms = 0.0;      // ScheduleParams::stroke_lag_ms of the clip: the clip's own stroke sync point
                                   // is commanded this much before planned_stroke_ms
  double end_ms = 0.0;             // the gesture contributes nothing from here on
  double fade_start_ms = 0.0;      // weight 1 until here, smooth fade to 0 at end_ms (== end_ms when uncut)
  // Weight 0 before entry_ms, smooth rise to 1 at full_weight_ms (both == start_ms unless co-articulated or
  // entered late: then the clip's preparation plays faded in, from the previous stroke or the audio start).
  double entry_ms = 0.0;
  double full_weight_ms = 0.0;
  int coarticulated_from = -1;  // word_index of the gesture this one was blended from, -1 if none
  bool forced = false;          // placed by a 'force' mark (docs/markup.md): wins overlaps with unforced ones
  std::string adjustment;       // kAdjust*
  animation::ClipPtr clip_ptr;
  std::vector<int> joint_of_track;  // clip track -> index into Timeline::joint_names(), -1 if unknown

  // Absolute sync points (ms) of the clip as placed.
  double SyncMs(double clip_time_s) const { return start_ms + clip_time_s * 1000.0; }
  // Where the clip commands its stroke (planned_stroke_ms - stroke_lag_ms).
  double CommandedStrokeMs() const { return planned_stroke_ms - stroke_lag_ms; }
  // 0..1 contribution at time t_ms (0 outside [entry_ms, end_ms)).
  double WeightAt(double t_ms) const;
};

struct DroppedGesture {
  std::string word;
  int word_index = 0;
  double word_onset_ms = 0.0;
  double intensity = 0.0;
  std::string clip;       // the clip it would have played
  std::string reason_id;  // kDrop*
  std::string reason;     // human-readable detail
};

struct TimelineSample {
  std::vector<double> positions;  // one per Timeline::joint_names(), clamped to the joint limits
  animation::EyeColors eyes;
};

class Timeline {
 public:
  const std::vector<ScheduledGesture>& gestures() const { return gestures_; }  // by start time
  const std::vector<DroppedGesture>& dropped() const { return dropped_; }      // by word index
  const std::vector<WordTiming>& words() const { return words_; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }  // the robot's joints, by name
  Emotion emotion() const { return emotion_; }
  const ScheduleParams& params() const { return params_; }
  double audio_end_ms() const { return audio_end_ms_; }
  double duration_s() const { return audio_end_ms_ / 1000.0; }
  const std::string& idle_clip() const { return idle_ ? idle_->name() : empty_; }
  const std::string& library_source() const { return library_source_; }
  const BeatLayer& beat_layer() const { return beat_layer_; }

  // Joint targets and eye colours at time_s seconds from the start of the audio. Weighs only the gestures that
  // can be active then (SpanIndex): O(log n) for n gestures, not O(n).
  TimelineSample Sample(double time_s) const;
  void Sample(double time_s, TimelineSample& out) const;

 private:
  friend Timeline BuildTimeline(const std::vector<WordPrediction>&, const std::vector<WordTiming>&, Emotion,
                                const animation::Library&, const ScheduleParams&);
  std::vector<ScheduledGesture> gestures_;
  SpanIndex gesture_spans_;  // gestures_' [start_ms, end_ms), for Sample
  std::vector<DroppedGesture> dropped_;
  std::vector<WordTiming> words_;
  std::vector<std::string> joint_names_;
  animation::RobotLimits robot_;
  animation::ClipPtr idle_;
  std::vector<int> idle_joint_of_track_;
  BeatLayer beat_layer_;
  Emotion emotion_ = Emotion::kNeutral;
  ScheduleParams params_;
  double audio_end_ms_ = 0.0;
  std::string library_source_;
  std::string empty_;
};

// Builds the timeline. Predictions refer to timings by word_index. Throws Error "schedule.lead_out_of_band"
// (lead outside [-160, 0]), "schedule.word_index" (a prediction's word_index has no timing),
// "schedule.word_mismatch" (prediction and timing name different words), "schedule.params" (other bad params).
Timeline BuildTimeline(const std::vector<WordPrediction>& predictions, const std::vector<WordTiming>& timings,
                       Emotion emotion, const animation::Library& library, const ScheduleParams& params = {});

}  // namespace gesture::schedule
