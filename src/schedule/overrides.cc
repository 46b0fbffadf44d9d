#include "schedule/overrides.h"

#include "core/error.h"
#include "schedule/timeline.h"

namespace gesture::schedule {
namespace {

Location Where(const text::WordOverride& o) { return {.file = o.source, .line = o.line, .column = o.column}; }

std::string ForWord(const text::WordOverride& o) {
  return "the word '" + o.word + "' (word " + std::to_string(o.word_index) + ")";
}

const animation::IntensityBin* FindBin(const animation::Library& library, const std::string& name) {
  for (const auto& bin : library.bins()) {
    if (bin.name == name) return &bin;
  }
  return nullptr;
}

// The bin that lists `clip` for `emotion`, else for any emotion; nullptr when no entry lists it.
const animation::IntensityBin* BinListing(const animation::Library& library, const std::string& clip, Emotion emotion) {
  auto lists = [&](Emotion e, const animation::IntensityBin& bin) {
    for (const auto& c : library.ClipsFor(e, bin.name)) {
      if (c->name() == clip) return true;
    }
    return false;
  };
  for (const auto& bin : library.bins()) {
    if (lists(emotion, bin)) return &bin;
  }
  for (Emotion e : kAllEmotions) {
    for (const auto& bin : library.bins()) {
      if (lists(e, bin)) return &bin;
    }
  }
  return nullptr;
}

double Centre(const animation::IntensityBin& bin) { return 0.5 * (bin.min + bin.max); }

}  // namespace

ResolvedWord ResolveWord(const WordPrediction& p, const text::WordOverride* o, Emotion emotion,
                         const animation::Library& library, double default_lead_ms) {
  ResolvedWord r;
  r.lead_ms = o && o->lead_ms ? static_cast<double>(*o->lead_ms) : default_lead_ms;
  r.forced = o && o->action == text::GestureAction::kForce;
  r.placed = r.forced || (p.placement && !(o && o->action == text::GestureAction::kNone));
  r.intensity = p.intensity;
  if (!r.placed) return r;

  const animation::IntensityBin* bin = nullptr;
  if (r.forced && !o->bin.empty()) {
    bin = FindBin(library, o->bin);
    if (!bin) {
      std::string names;
      for (const auto& b : library.bins()) names += (names.empty() ? "" : ", ") + b.name;
      throw Error("markup.bin",
                  "bin '" + o->bin + "' for " + ForWord(*o) + " is not a bin of the library " + library.source() +
                      "; expected one of: " + names,
                  Where(*o));
    }
    r.intensity = Centre(*bin);
  }
  if (r.forced && !o->clip.empty()) {
    for (const animation::ClipPtr& c : library.all_clips()) {
      if (c->name() == o->clip && c != library.idle()) r.clip = c;
    }
    if (!r.clip) {
      std::string names;
      for (const animation::ClipPtr& c : library.all_clips()) {
        if (c != library.idle()) names += (names.empty() ? "" : ", ") + c->name();
      }
      throw Error("markup.clip",
                  "clip '" + o->clip + "' for " + ForWord(*o) + " is not a gesture clip of the library " +
                      library.source() + "; expected one of: " + names,
                  Where(*o));
    }
    if (!bin) {
      bin = BinListing(library, o->clip, emotion);
      if (bin) r.intensity = Centre(*bin);
    }
  }
  if (!bin) bin = &library.BinFor(r.intensity);
  r.bin = bin->name;
  return r;
}

std::vector<const text::WordOverride*> OverridesByWord(const std::vector<text::WordOverride>& overrides,
                                                       size_t word_count) {
  std::vector<const text::WordOverride*> by_word(word_count, nullptr);
  for (size_t k = 0; k < overrides.size(); ++k) {
    const text::WordOverride& o = overrides[k];
    const std::string field = "overrides[" + std::to_string(k) + "]";
    if (o.word_index < 0 || static_cast<size_t>(o.word_index) >= word_count) {
      throw Error("schedule.params",
                  "override for word " + std::to_string(o.word_index) + " ('" + o.word + "'), but there are " +
                      std::to_string(word_count) + " words",
                  {.field = field});
    }
    if (by_word[static_cast<size_t>(o.word_index)]) {
      throw Error("schedule.params",
                  "a second override for word " + std::to_string(o.word_index) + " ('" + o.word +
                      "'); expected at most one per word",
                  {.field = field});
    }
    by_word[static_cast<size_t>(o.word_index)] = &o;
  }
  return by_word;
}

std::vector<WordPrediction> ApplyOverrides(std::vector<WordPrediction> predictions,
                                           const std::vector<text::WordOverride>& overrides, Emotion emotion,
                                           const animation::Library& library) {
  if (overrides.empty()) return predictions;
  const auto by_word = OverridesByWord(overrides, predictions.size());
  for (WordPrediction& p : predictions) {
    if (p.word_index < 0 || static_cast<size_t>(p.word_index) >= by_word.size()) continue;
    const text::WordOverride* o = by_word[static_cast<size_t>(p.word_index)];
    if (!o || o->action == text::GestureAction::kPredicted) continue;
    const ResolvedWord r = ResolveWord(p, o, emotion, library, /*default_lead_ms=*/0.0);  // the lead is not used here
    p.placement = r.placed;
    if (r.placed) p.intensity = r.intensity;
  }
  return predictions;
}

}  // namespace gesture::schedule
