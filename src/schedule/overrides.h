// Author overrides from the text's markup (text::ParseMarkup, docs/markup.md) against an animation library: what a
// word's mark makes of its prediction (placed or not, intensity, bin, clip, lead). BuildTimeline uses it for
// ScheduleParams::overrides; the pipeline and `gesture predict` use ApplyOverrides for prediction.json, so both
// read the marks the same way.
//
// Usage:
//   text::MarkedText marked = text::ParseMarkup(text);
//   auto predictions = predictor->Predict(marked.text, emotion);
//   predictions = schedule::ApplyOverrides(predictions, marked.overrides, emotion, library);  // prediction.json
//   ScheduleParams params;
//   params.overrides = marked.overrides;                                                     // clip, bin, lead
//   Timeline tl = BuildTimeline(predictions, timings, emotion, library, params);
#pragma once

#include <vector>

#include "animation/library.h"
#include "core/emotion.h"
#include "core/types.h"
#include "text/markup.h"

namespace gesture::schedule {

// One word as its prediction and its override (or none) decide it.
struct ResolvedWord {
  bool placed = false;      // force: true; none: false; otherwise the prediction's placement
  bool forced = false;      // placed by a "force" mark
  double intensity = 0.0;   // force with bin= (or a clip listed under a bin): that bin's centre; else predicted
  std::string bin;          // bin name (placed words only)
  animation::ClipPtr clip;  // the clip a clip= mark names; nullptr: the scheduler picks a variant of (emotion, bin)
  double lead_ms = 0.0;     // lead= if given, else the default lead
};

// Rules (docs/markup.md, "What a mark does"):
//  - force: placed. bin=B: bin B, intensity = (B.min + B.max) / 2. clip=C: clip C; its bin is the bin that lists C
//    for `emotion` (else for any emotion; else the predicted intensity's bin), and its intensity that bin's centre
//    unless bin= is given too. Neither: the predicted intensity and its bin, as for an unmarked word.
//  - none: not placed. lead= alone: the prediction decides; a placed word gets that lead.
// Throws Error "markup.clip" / "markup.bin" (a name the library lacks; at the mark's source:line:column, listing
// the valid names).
ResolvedWord ResolveWord(const WordPrediction& prediction, const text::WordOverride* override_, Emotion emotion,
                         const animation::Library& library, double default_lead_ms);

// overrides[k] by word index (nullptr where none), for `word_count` words. Throws Error "schedule.params" for a
// word_index outside [0, word_count) or given twice.
std::vector<const text::WordOverride*> OverridesByWord(const std::vector<text::WordOverride>& overrides,
                                                       size_t word_count);

// The predictions as the marks change them: force -> placement true and the resolved intensity; none -> placement
// false. placement_probability stays the model's. Errors as ResolveWord and OverridesByWord (word_count = the
// number of predictions).
std::vector<WordPrediction> ApplyOverrides(std::vector<WordPrediction> predictions,
                                           const std::vector<text::WordOverride>& overrides, Emotion emotion,
                                           const animation::Library& library);

}  // namespace gesture::schedule
