// A timing report compared with its golden: which gestures appeared or vanished, which changed clip, and which
// moved (start, planned stroke, simulated stroke, frame stroke or word onset) by more than a tolerance.
//
//   auto actual = gesture::report::ReadTimingReport("out/wave/timing.json");
//   auto golden = gesture::report::ReadTimingReport("renders/regression/wave/timing.json");
//   gesture::golden::TimingComparison cmp = gesture::golden::CompareTimings(actual, golden);
//   for (const auto& f : cmp.findings) std::puts(f.Describe().c_str());
//   // 'wave' (word 3, clip joy_high): start_ms moved -200.0 ms (812.0 -> 612.0; tolerance 33.3 ms)
//
// Gestures are matched by (word_index, word); several gestures on one word are matched in order. Beats are matched
// in time order, each golden beat with the first unmatched one within the tolerance. The delivered
// video's figures (its offsets, frame differences) are not compared, they vary by fractions of a millisecond or a
// level: a video that stopped passing its check is the finding.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "report/timing_report.h"

namespace gesture::golden {

struct TimingCompareParams {
  // A time that differs from the golden by more than this is a finding; unset: one frame period of the golden
  // (its summary.frame_period_ms).
  std::optional<double> tolerance_ms;
  // A matched beat's amplitude may differ by this share of the golden's (plus 1e-4 rad for rounding).
  double beat_amplitude_tolerance = 0.1;
};

struct TimingFinding {
  enum class Kind {
    kMoved,        // `field` differs by more than the tolerance
    kAppeared,     // a gesture the golden does not have
    kVanished,     // a golden gesture that is gone
    kClipChanged,  // the word plays another clip
    kVideoFailed,  // the delivered video failed its check, and the golden's did not (or it has none)
    // Beats (report::TimingReport::beats), matched by time within the tolerance: time_ms is golden_ms/actual_ms.
    kBeatAppeared,   // a beat the golden does not have (or the whole layer, when the golden has none)
    kBeatVanished,   // a golden beat that is gone
    kBeatAmplitude,  // a matched beat's amplitude differs by more than beat_amplitude_tolerance (detail says)
  };
  Kind kind = Kind::kMoved;
  std::string word;
  int word_index = 0;
  std::string clip;         // the clip now (the golden's for kVanished)
  std::string golden_clip;  // the golden's clip (kClipChanged)
  std::string field;        // kMoved: start_ms, planned_stroke_ms, sim_stroke_ms, frame_stroke_ms, word_onset_ms
  double golden_ms = 0.0;   // kMoved: the golden's value; kAppeared/kVanished: the gesture's simulated stroke
  double actual_ms = 0.0;
  double moved_ms = 0.0;  // actual - golden (kMoved)
  double tolerance_ms = 0.0;
  std::string detail;  // kVideoFailed: the video check's failures, "; "-separated

  // One line naming the word, the clip and how far it moved (kVideoFailed: what failed).
  std::string Describe() const;
};

// "moved", "appeared", "vanished", "clip_changed", "video_failed", "beat_appeared", "beat_vanished",
// "beat_amplitude".
const char* TimingFindingKindName(TimingFinding::Kind kind);

struct TimingComparison {
  double tolerance_ms = 0.0;            // the tolerance used
  int matched = 0;                      // gestures found in both
  std::vector<TimingFinding> findings;  // in word order
  bool ok() const { return findings.empty(); }
};

// Throws Error "golden.params" (field tolerance_ms) for a negative or non-finite tolerance.
TimingComparison CompareTimings(const report::TimingReport& actual, const report::TimingReport& golden,
                                const TimingCompareParams& params = {});

}  // namespace gesture::golden
