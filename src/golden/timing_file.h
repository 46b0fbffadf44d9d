// timing.json read back (the file `gesture render` writes; format: docs/timing-checks.md), and its bands
// evaluated again for `gesture check`.
//
//   gesture::golden::TimingFile file = gesture::golden::ReadTimingFile("renders/wave/timing.json");
//   auto outside = gesture::golden::GesturesOutsideBand(file, gesture::golden::RequiredBand::kLenient);
//   outside.empty();  // == file.summary.pass for the lenient band
//
// The band rule is golden/bands.h (the one check uses when it writes the file), applied with the limits the file itself
// records in summary.bands, so a report is judged by the bands it was written with. Reading also checks that
// each gesture's recorded band is the one its delta_ms falls into.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "golden/bands.h"

namespace gesture::golden {

// One entry of timing.json's "gestures".
struct GestureTiming {
  std::string word;
  int word_index = 0;
  double word_onset_ms = 0.0;
  std::string clip;
  std::string stroke_joint;
  double start_ms = 0.0;
  double planned_stroke_ms = 0.0;
  double sim_stroke_ms = 0.0;
  double delta_ms = 0.0;          // sim_stroke_ms - word_onset_ms
  Band band = Band::kMiss;
  std::optional<double> frame_stroke_ms;  // null in a --no-video render
  std::optional<double> frame_delta_ms;
};

struct TimingFileSummary {
  int gestures = 0;
  int tight = 0;
  int lenient = 0;
  int miss = 0;
  double mean_delta_ms = 0.0;
  double max_abs_delta_ms = 0.0;
  double mean_sim_lag_ms = 0.0;
  std::optional<double> max_sim_frame_disagreement_ms;
  double frame_period_ms = 0.0;
  bool pass = false;
  // Synchrony scores (docs/timing-checks.md, "Synchrony metrics"); informational, never judged. Absent in
  // files written before they existed (has_sync false); a score is nullopt when it was undefined (null).
  bool has_sync = false;
  std::optional<double> beat_consistency;
  std::optional<double> beat_align;
  int audio_onsets = 0;             // summary.sync_counts, 0 when absent
  int bc_motion_beats = 0;
  int beat_align_motion_beats = 0;
  int sync_joints = 0;
};

struct TimingFile {
  std::string path;  // as given (for messages)
  std::vector<GestureTiming> gestures;
  TimingFileSummary summary;
  BandLimits bands;
};

// Throws Error "check.read" when the file cannot be read, "check.input" (with file, line for JSON syntax errors,
// and the field, e.g. "gestures[2].sim_stroke_ms") when it is not a valid timing.json: a required field is
// missing or has the wrong type, a recorded band is not the band of its delta_ms, summary.gestures is not the
// number of gestures, or a synchrony score is outside [0, 1]. The synchrony fields are optional.
TimingFile ReadTimingFile(const std::string& path);
TimingFile ParseTimingFile(const std::string& text, const std::string& path);

// Which band every gesture must reach: kTight, or kLenient (tight or lenient; this is summary.pass).
enum class RequiredBand { kTight, kLenient };
// "tight" | "lenient"; throws Error "cli.band" otherwise.
RequiredBand ParseRequiredBand(const std::string& name);
std::string_view RequiredBandName(RequiredBand band);

// Indices into file.gestures of the gestures outside the required band.
std::vector<int> GesturesOutsideBand(const TimingFile& file, RequiredBand required);

}  // namespace gesture::golden
