// Module report: the render folder's read-back formats (timing.json, timeline.json's plan), bands, stroke window.
// timing.json: for every scheduled gesture, the word onset, the planned stroke, and the stroke measured from
// the simulation (and from the frames when they were rendered), with its band; a summary with the bands the
// report was judged by and the synchrony scores; the check of the delivered video. One struct, one writer, one reader
// (format: docs/timing-checks.md). check fills it; golden, review, regress, mapping and batch read it back.
//
//   report::TimingReport r = check::MeasureTimings(planned, playback, fps);
//   WriteFileAtomic("timing.json", report::TimingReportToJson(r).dump(2) + "\n");
//   report::TimingReport back = report::ReadTimingReport("timing.json");   // strict: see ParseTimingReport
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "report/bands.h"

namespace gesture::report {

// One scheduled gesture as the timing check sees it. timing.json records word .. planned_stroke_ms; the rest is
// what the measurement needs and is not read back (left at its default by the reader).
struct PlannedStroke {
  std::string word;
  int word_index = 0;
  double word_onset_ms = 0.0;
  std::string clip;
  std::string stroke_joint;
  int stroke_direction = 0;  // +1 / -1: the stroke is a maximum / minimum of the stroke joint; 0: unknown
  double start_ms = 0.0;     // clip start in playback time
  double entry_ms = 0.0;     // the robot leaves the previous gesture here (after start_ms when co-articulated:
                             // the hand-over plus the clip's actuator lag); the search starts no earlier
  double planned_stroke_ms = 0.0;
  double end_ms = 0.0;  // clip end (or cut point)
};

struct MeasuredStroke {
  PlannedStroke planned;
  double sim_stroke_ms = 0.0;
  double delta_ms = 0.0;  // sim_stroke_ms - word_onset_ms
  Band band = Band::kMiss;
  std::optional<double> frame_stroke_ms;  // from the rendered frames (the pixel witness); null with a reason
  std::optional<double> frame_delta_ms;
  std::string frame_reason;  // why frame_stroke_ms is null (kFrameReason*); empty when it is set
};

// Why a gesture has no frame stroke (timing.json's frame_reason, docs/timing-checks.md).
inline constexpr const char* kFrameReasonNoVideo = "no_video";  // no frames were rendered (--no-video)
// The camera cannot see the stroke joint move at this size (its calibration probe moved its parts less than
// check::PixelPoseParams::visible_probe_px).
inline constexpr const char* kFrameReasonNotVisible = "not_visible";
inline constexpr const char* kFrameReasonOccluded = "occluded";  // the stroke joint's parts hidden at the peak
// The top of the stroke, where its arrival is decided, moves the stroke joint's parts by less than
// check::StrokeMeterParams::min_arrival_px.
inline constexpr const char* kFrameReasonBelowResolution = "below_resolution";
inline constexpr const char* kFrameReasonNoFrame = "no_frame";  // no frame was shown inside the search window

// The render's speech/motion synchrony scores (docs/timing-checks.md, "Synchrony metrics"): reported, never a
// pass/fail criterion.
struct SyncSummary {
  std::optional<double> beat_consistency;  // BEAT/EMAGE BC; nullopt when the audio has no onsets or no joint moved
  std::optional<double> beat_align;        // AIST++ BeatAlign; nullopt when the audio has no onsets
  // Their chance level: the same motion against random onsets (sync::ChanceSyncScores); nullopt in files written
  // before it, and exactly when the score is nullopt.
  std::optional<double> beat_consistency_control;
  std::optional<double> beat_align_control;
  int audio_onsets = 0;
  int bc_motion_beats = 0;                 // per-joint motion beats, summed over the joints
  int beat_align_motion_beats = 0;         // kinetic-envelope motion beats
  int joints = 0;                          // moving joints both scores used
  std::optional<int> beats;                // beat-layer events the render played; nullopt: not recorded
  std::optional<double> beats_per_second;  // their rate over the utterance; nullopt: not recorded
};

// A synchrony score's lift over its chance level as the files hold both (rounded to 0.001), so that score, chance
// and lift as printed add up; never -0. `gesture check` and the review page print it.
double LiftOverChance(double score, double chance);

struct TimingSummary {
  int gestures = 0;
  int tight = 0;
  int lenient = 0;  // within lenient but not tight
  int miss = 0;
  double mean_delta_ms = 0.0;
  double max_abs_delta_ms = 0.0;
  double mean_sim_lag_ms = 0.0;                         // mean sim_stroke - planned_stroke (actuator tracking lag)
  std::optional<double> max_sim_frame_disagreement_ms;  // over the gestures with a frame stroke
  int frames_unmeasured = 0;  // gestures whose frames were rendered but give no frame stroke (frame_reason)
  double frame_period_ms = 0.0;
  bool pass = false;  // every gesture within the lenient band
  // Written as beat_consistency, beat_align, their _control, sync_counts (and beats, beats_per_second when set)
  // when set.
  std::optional<SyncSummary> sync;
};

// The limits a VideoCheck was judged by (check::VideoCheckParams), recorded with it.
struct VideoCheckLimits {
  double av_offset_ms = 0.0;        // |av_offset_ms| allowed
  double audio_lag_ms = 0.0;        // |audio_lag_ms| allowed
  double stroke_frame_diff = 0.0;   // mean abs difference (0..255) allowed per stroke frame
  double onset_tolerance_ms = 0.0;  // a speech.wav onset matches a decoded onset this close
  double onset_match = 0.0;         // the fraction of speech.wav's onsets that must match
};

// The delivered video.mp4 read back (check::CheckDeliveredVideo; docs/timing-checks.md, "Delivered video"):
// written as timing.json's "video" section, absent in a --no-video render.
struct VideoCheck {
  std::optional<double> av_offset_ms;       // audio start - video start as presented (edit lists applied); null:
                                            // the video has no audio track
  std::optional<double> audio_lag_ms;       // the decoded audio against speech.wav (cross-correlation) relative to
                                            // the first frame; null: no audio track, or speech.wav is silent
  std::optional<double> audio_correlation;  // normalized cross-correlation at audio_lag_ms
  int frames = 0;                           // frames decoded from the video
  int expected_frames = 0;                  // frames the playback rendered
  int stroke_frames = 0;                    // stroke thumbnails compared with their decoded frames
  double max_stroke_frame_diff = 0.0;       // the worst one's mean abs difference (0..255)
  bool stroke_frames_match = true;
  int speech_onsets = 0;   // audio onsets of speech.wav
  int matched_onsets = 0;  // of those, with a decoded onset within limits.onset_tolerance_ms
  bool audio_onsets_match = true;
  VideoCheckLimits limits;
  std::vector<std::string> failures;  // one message per failed criterion
  bool pass = true;                   // failures is empty
};

// One beat of the beat layer as played (timeline.json's beats, docs/timing-checks.md "beats"): what a golden
// compares, so that a change to a beat style is caught like a clip edit.
struct BeatRecord {
  double time_ms = 0.0;    // where the robot's motion should turn (the speech event)
  double amplitude = 0.0;  // the style's largest joint at the beat (rad, or m for a slide)
  std::string joint;
  std::string source;   // "onset", "stress" or "word"
  int word_index = -1;  // -1 in a pause
};

struct TimingReport {
  std::vector<MeasuredStroke> gestures;
  TimingSummary summary;
  BandLimits bands;
  std::optional<VideoCheck> video;               // written as "video"
  std::optional<std::vector<BeatRecord>> beats;  // written as "beats"; unset: the render played no beat layer
};

// The report's verdict (summary.pass), one rule for every writer: no gesture missed the lenient band, and the
// delivered video passed its check when there is one.
bool TimingReportPasses(const TimingReport& report);

// The report's JSON: times rounded to 0.1 ms (the video's offset and lag to 0.01 ms), synchrony scores and their
// controls to 0.001, the beat rate to 0.01.
nlohmann::json TimingReportToJson(const TimingReport& report);

// Reads a report back with one strictness for every reader. Error "report.input" names `file` and the field
// (e.g. "gestures[2].sim_stroke_ms"), with the line for JSON syntax errors, when: a required field is missing or
// has the wrong type, a number is not finite, summary.bands has tight min > max, summary.frame_period_ms is not
// positive, a word index or a synchrony count is negative, a recorded band is not the band its delta_ms falls in
// under summary.bands, summary.gestures is not the number of gestures, a synchrony score or control is outside
// [0, 1], or summary.beats or beats_per_second is negative. The synchrony fields are optional each (summary.sync
// is set when any of beat_consistency, beat_align, their _control, sync_counts, beats and beats_per_second is
// present). The "video" section is optional; when present every field but the three nullable ones is
// required, counts are >= 0, matched_onsets <= speech_onsets, audio_correlation is in [-1, 1], and pass must be
// true exactly when failures is empty.
TimingReport TimingReportFromJson(const nlohmann::json& doc, const std::string& file);
TimingReport ParseTimingReport(const std::string& text, const std::string& file);
// Error "report.read" when `path` is a folder or cannot be read; then ParseTimingReport's errors.
TimingReport ReadTimingReport(const std::string& path);

// The text of a render-folder file for the readers above: Error "report.read" when `path` is a folder or cannot
// be read; `what` names the file's content in the message ("timing report").
std::string ReadReportFile(const std::string& path, const std::string& what);

// Indices into report.gestures of the gestures outside the required band under the report's own limits.
std::vector<int> GesturesOutsideBand(const TimingReport& report, RequiredBand required);
// Indices of the gestures whose frame stroke is more than max_ms from their simulated stroke (the two witnesses
// disagree); a gesture without a frame stroke never counts.
std::vector<int> GesturesDisagreeing(const TimingReport& report, double max_ms);
// The default limit of that: one frame period, plus 0.1 ms for the file's rounding.
inline double DefaultMaxDisagreementMs(const TimingReport& report) { return report.summary.frame_period_ms + 0.1; }

}  // namespace gesture::report
