// Module golden: a timing report judged against a band, and compared with golden timings and frames (`gesture check`).
// `gesture check` as a function: a render folder's timing.json judged against a band, by its delivered video's
// check and, optionally, against a golden timing.json; the printed report as text.
//
//   gesture::golden::CheckResult r = gesture::golden::RunCheck({.input = "renders/wave", .golden = "g.json"});
//   std::fputs(gesture::golden::FormatCheck(r).c_str(), stdout);
//   return r.pass() ? 0 : 1;
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "golden/timing_compare.h"
#include "report/timing_report.h"

namespace gesture::golden {

struct CheckParams {
  std::string input;  // a render folder (its timing.json is read) or a timing.json file
  report::RequiredBand band = report::RequiredBand::kLenient;
  std::string golden;                  // golden timing.json; empty: no golden comparison
  std::optional<double> tolerance_ms;  // unset: one frame period of the golden
  // The two witnesses may disagree by this much (|frame_stroke_ms - sim_stroke_ms|); unset: one frame period of
  // the report (summary.frame_period_ms).
  std::optional<double> max_disagreement_ms;
};

struct CheckResult {
  CheckParams params;
  std::string timing_path;  // the file read
  report::TimingReport report;
  std::vector<int> outside_band;     // indices into report.gestures
  double max_disagreement_ms = 0.0;  // the limit applied
  std::vector<int> disagreeing;      // indices of gestures whose witnesses disagree by more
  std::optional<report::TimingReport> golden;
  std::optional<TimingComparison> comparison;
  bool video_failed() const { return report.video && !report.video->pass; }
  bool pass() const {
    return outside_band.empty() && disagreeing.empty() && (!comparison || comparison->ok()) && !video_failed();
  }
};

// One reason a check failed: the line `gesture check` prints after "FAIL ", with what it is about as data.
struct CheckFinding {
  // "outside_band", "disagreement" (frame and simulated strokes too far apart), "video" (one of the delivered
  // video's failures), or a golden finding's TimingFindingKindName ("moved", "appeared", ...).
  std::string kind;
  int gesture = -1;     // index into report.gestures for outside_band and disagreement; -1 otherwise
  std::string word;     // "" for video findings and beats
  int word_index = -1;  // -1 for video findings
  std::string clip;     // the clip (a beat's joint); "" for video findings
  std::string message;  // the line after "FAIL "
};

// Every finding of a check, in the order `gesture check` prints them: outside the band, witness disagreements,
// video failures, golden findings. Empty when result.pass().
std::vector<CheckFinding> CheckFindings(const CheckResult& result);

// The input is `input/timing.json` when `input` is a folder. Throws the errors of report::ReadTimingReport
// ("report.read", "report.input"), for the input and the golden, and "golden.params" for a bad tolerance or
// disagreement limit (field tolerance_ms / max_disagreement_ms).
CheckResult RunCheck(const CheckParams& params);

// The gesture table: a header and one line per gesture (word index, word, clip, onset, planned, simulated and
// frame stroke, delta, band), times in ms; "-" for a missing frame stroke.
std::string FormatGestureTable(const report::TimingReport& report);
// One line: counts per band, mean and largest |delta|, actuator lag, sim/frame disagreement.
std::string FormatSummary(const report::TimingReport& report);
// One line on the delivered video's check (offset, lag, frames, stroke frames, onsets, verdict); "" when the
// report has none (a --no-video render).
std::string FormatVideo(const report::TimingReport& report);
// The whole report of `gesture check`: table, summary, video, band verdict, golden verdict, one "FAIL ..." line
// per problem, and a last line "result: PASS" or "result: FAIL (...)".
std::string FormatCheck(const CheckResult& result);

}  // namespace gesture::golden
