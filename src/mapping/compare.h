// Mapping prototyping, part 2: A/B. Renders the same speech and the same predictions with two mappings and
// reports what changed.
//
//   pipeline::RenderJob job;                 // text, emotion, model, ...; job.mapping is A ("" = shipped)
//   job.text = "The huge wave crashed on the tiny boat.";
//   ComparisonResult r = CompareMappings(job, "my_library/library.json", "renders/ab");
//   // renders/ab/A/, renders/ab/B/        both full render folders (timing.json each)
//   // renders/ab/side_by_side.mp4         A left, B right, each half labelled, with the speech
//   // renders/ab/changes.json, changes.md  per gesture word: clip A/B, stroke A/B, delta B - A, bands; the
//   //                                      clips either mapping remapped, and where they played
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "check/measure.h"
#include "pipeline/render_job.h"
#include "report/timeline_file.h"

namespace gesture::mapping {

struct GestureChange {
  int word_index = 0;
  std::string word;
  double word_onset_ms = 0.0;
  std::string clip_a, clip_b;                      // "" when that side has no gesture on the word
  std::optional<double> stroke_a_ms, stroke_b_ms;  // simulated strokes
  std::optional<double> stroke_delta_ms;           // stroke_b - stroke_a, when both exist
  std::string band_a, band_b;
  bool changed = false;  // clip differs, a side lacks the gesture, or |delta| > 1 frame
  // What that side's clip was authored for, when its mapping remapped it to this emotion or bin (timeline.json's
  // "authored_for")
  std::optional<report::TimelineAuthoredFor> authored_for_a, authored_for_b;
};

// A clip one side's mapping lists under the job's emotion and another bin or emotion than its metadata names.
struct RemapUse {
  animation::ClipRemap remap;
  std::vector<int> word_indices;  // the gestures of that side that played it there
};

struct ComparisonResult {
  std::string mapping_a, mapping_b;    // library names
  std::vector<GestureChange> changes;  // by word index, every word with a gesture on either side
  int changed = 0;
  report::TimingSummary summary_a, summary_b;
  std::vector<RemapUse> remaps_a, remaps_b;  // index order
};

// Throws the pipeline's errors (for either side) and Error "video.tile" when the side-by-side video fails.
ComparisonResult CompareMappings(const pipeline::RenderJob& job_a, const std::string& mapping_b,
                                 const std::string& output_dir);

// The changes table as GitHub-flavoured Markdown (also printed by `gesture render --compare`).
std::string ChangesToMarkdown(const ComparisonResult& result);

}  // namespace gesture::mapping
