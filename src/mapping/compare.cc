#include "mapping/compare.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "core/format.h"
#include "mapping/tile_video.h"
#include "pipeline/render_resources.h"

namespace gesture::mapping {
namespace {

nlohmann::json OptionalMs(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

// The beat layer's figures of one side (docs/mapping-prototyping.md, "A/B"): what a change to a beat style moves.
bool HasBeats(const report::TimingSummary& s) { return s.sync && s.sync->beats; }

nlohmann::json BeatFigures(const report::TimingSummary& s) {
  if (!HasBeats(s)) return nullptr;
  const report::SyncSummary& y = *s.sync;
  return {{"beats", *y.beats},
          {"beats_per_second", y.beats_per_second ? nlohmann::json(*y.beats_per_second) : nlohmann::json(nullptr)},
          {"beat_align", OptionalMs(y.beat_align)},
          {"beat_align_control", OptionalMs(y.beat_align_control)}};
}

std::string BeatLine(const report::TimingSummary& s) {
  if (!HasBeats(s)) return "no beat layer";
  const report::SyncSummary& y = *s.sync;
  std::string out = std::to_string(*y.beats) + " beats (" + FormatFixed(y.beats_per_second.value_or(0.0), 2) + "/s)";
  if (y.beat_align && y.beat_align_control)
    out += ", BeatAlign " + FormatFixed(*y.beat_align, 3) + " (chance " + FormatFixed(*y.beat_align_control, 3) + ")";
  return out;
}

// The remaps of one side's mapping under the job's emotion, with the gestures of its timeline that played them.
std::vector<RemapUse> RemapUses(const pipeline::RenderOutputs& out, Emotion emotion, const report::TimelineFile& plan) {
  std::vector<RemapUse> uses;
  for (const animation::ClipRemap& remap : out.remaps) {
    if (remap.emotion != emotion) continue;
    RemapUse use{remap, {}};
    for (const report::TimelineGesture& g : plan.gestures)
      if (g.authored_for && g.clip == remap.clip && g.bin == remap.bin) use.word_indices.push_back(g.word_index);
    uses.push_back(std::move(use));
  }
  return uses;
}

nlohmann::json AuthoredForJson(const std::string& emotion, const std::string& bin) {
  return {{"emotion", emotion}, {"bin", bin}};
}

nlohmann::json RemapsJson(const std::vector<RemapUse>& uses) {
  nlohmann::json out = nlohmann::json::array();
  for (const RemapUse& u : uses)
    out.push_back({{"clip", u.remap.clip},
                   {"authored_for", AuthoredForJson(u.remap.authored_emotion, u.remap.authored_bin)},
                   {"emotion", std::string(EmotionName(u.remap.emotion))},
                   {"bin", u.remap.bin},
                   {"field", u.remap.field},
                   {"word_indices", u.word_indices}});
  return out;
}

// "- B: joy_high (authored for joy/high) as joy/mid (clips.joy.mid[0]): played on "wave" (word 1)"
std::string RemapLines(const char* side, const std::vector<RemapUse>& uses, const std::vector<GestureChange>& changes) {
  std::string md;
  for (const RemapUse& u : uses) {
    md += std::string("- ") + side + ": " + u.remap.clip + " (authored for " + u.remap.authored_emotion + "/" +
          u.remap.authored_bin + ") as " + std::string(EmotionName(u.remap.emotion)) + "/" + u.remap.bin + " (" +
          u.remap.field + "): ";
    if (u.word_indices.empty()) md += "not played";
    for (size_t i = 0; i < u.word_indices.size(); ++i) {
      std::string word;
      for (const GestureChange& c : changes)
        if (c.word_index == u.word_indices[i]) word = c.word;
      md += (i == 0 ? "played on \"" : ", \"") + word + "\" (word " + std::to_string(u.word_indices[i]) + ")";
    }
    md += "\n";
  }
  return md;
}

std::string FormatMs(const std::optional<double>& v, bool sign = false) {
  if (!v) return "-";
  return sign ? FormatSignedFixed(*v, 1) : FormatFixed(*v, 1);
}

}  // namespace

ComparisonResult CompareMappings(const pipeline::RenderJob& job_a, const std::string& mapping_b,
                                 const std::string& output_dir) {
  // One speech and one prediction for both sides: the comparison isolates the mapping. One scene and predictor,
  // and the lags of the clips both mappings hold, for both.
  pipeline::RenderJob shared = job_a;
  if (!shared.resources) shared.resources = std::make_shared<pipeline::RenderResources>();
  const pipeline::PreparedInputs prepared = pipeline::PrepareSpeechAndPrediction(shared);
  pipeline::RenderJob a = shared, b = shared;
  a.output_dir = output_dir + "/A";
  b.output_dir = output_dir + "/B";
  b.mapping = mapping_b;
  std::fprintf(stderr, "[compare] A: %s\n", a.mapping.empty() ? "animations/library.json" : a.mapping.c_str());
  const pipeline::RenderOutputs out_a = pipeline::RenderPrepared(a, prepared);
  std::fprintf(stderr, "[compare] B: %s\n", b.mapping.c_str());
  const pipeline::RenderOutputs out_b = pipeline::RenderPrepared(b, prepared);
  std::fprintf(stderr, "[compare] %s\n", pipeline::DescribeResourcesStats(shared.resources->stats()).c_str());

  ComparisonResult result;
  result.mapping_a = out_a.library_name;
  result.mapping_b = out_b.library_name;
  result.summary_a = out_a.report.summary;
  result.summary_b = out_b.report.summary;
  const report::TimelineFile plan_a = report::ReadTimelineFile(a.output_dir + "/timeline.json");
  const report::TimelineFile plan_b = report::ReadTimelineFile(b.output_dir + "/timeline.json");
  result.remaps_a = RemapUses(out_a, job_a.emotion, plan_a);
  result.remaps_b = RemapUses(out_b, job_a.emotion, plan_b);
  const double frame_ms = 1000.0 / job_a.fps;
  std::map<int, GestureChange> by_word;
  for (const report::MeasuredStroke& g : out_a.report.gestures) {
    GestureChange& c = by_word[g.planned.word_index];
    c.word_index = g.planned.word_index;
    c.word = g.planned.word;
    c.word_onset_ms = g.planned.word_onset_ms;
    c.clip_a = g.planned.clip;
    c.stroke_a_ms = g.sim_stroke_ms;
    c.band_a = std::string(report::BandName(g.band));
  }
  for (const report::MeasuredStroke& g : out_b.report.gestures) {
    GestureChange& c = by_word[g.planned.word_index];
    c.word_index = g.planned.word_index;
    c.word = g.planned.word;
    c.word_onset_ms = g.planned.word_onset_ms;
    c.clip_b = g.planned.clip;
    c.stroke_b_ms = g.sim_stroke_ms;
    c.band_b = std::string(report::BandName(g.band));
  }
  for (const report::TimelineGesture& g : plan_a.gestures)
    if (g.authored_for) by_word[g.word_index].authored_for_a = g.authored_for;
  for (const report::TimelineGesture& g : plan_b.gestures)
    if (g.authored_for) by_word[g.word_index].authored_for_b = g.authored_for;
  for (auto& [index, c] : by_word) {
    if (c.stroke_a_ms && c.stroke_b_ms) c.stroke_delta_ms = *c.stroke_b_ms - *c.stroke_a_ms;
    c.changed = c.clip_a != c.clip_b || !c.stroke_delta_ms || std::abs(*c.stroke_delta_ms) > frame_ms;
    result.changed += c.changed ? 1 : 0;
    result.changes.push_back(c);
  }

  nlohmann::json rows = nlohmann::json::array();
  for (const GestureChange& c : result.changes) {
    rows.push_back({{"word_index", c.word_index},
                    {"word", c.word},
                    {"word_onset_ms", c.word_onset_ms},
                    {"clip_a", c.clip_a},
                    {"clip_b", c.clip_b},
                    {"sim_stroke_a_ms", OptionalMs(c.stroke_a_ms)},
                    {"sim_stroke_b_ms", OptionalMs(c.stroke_b_ms)},
                    {"stroke_delta_ms", OptionalMs(c.stroke_delta_ms)},
                    {"band_a", c.band_a},
                    {"band_b", c.band_b},
                    {"changed", c.changed}});
    // Only for a remapped clip, so that the other rows read as before.
    if (c.authored_for_a)
      rows.back()["authored_for_a"] = AuthoredForJson(c.authored_for_a->emotion, c.authored_for_a->bin);
    if (c.authored_for_b)
      rows.back()["authored_for_b"] = AuthoredForJson(c.authored_for_b->emotion, c.authored_for_b->bin);
  }
  nlohmann::json doc = {{"format", "gesture-compare/1"},   {"text", prepared.speech.text},
                        {"mapping_a", result.mapping_a},   {"mapping_b", result.mapping_b},
                        {"pass_a", result.summary_a.pass}, {"pass_b", result.summary_b.pass},
                        {"changed", result.changed},       {"gestures", rows}};
  if (!result.remaps_a.empty() || !result.remaps_b.empty())
    doc["remaps"] = {{"a", RemapsJson(result.remaps_a)}, {"b", RemapsJson(result.remaps_b)}};
  if (HasBeats(result.summary_a) || HasBeats(result.summary_b))
    doc["beats"] = {{"a", BeatFigures(result.summary_a)}, {"b", BeatFigures(result.summary_b)}};
  WriteFileAtomic(output_dir + "/changes.json", doc.dump(2) + "\n");
  WriteFileAtomic(output_dir + "/changes.md", ChangesToMarkdown(result));
  if (job_a.video) {
    TileVideos({.inputs = {a.output_dir + "/video.mp4", b.output_dir + "/video.mp4"},
                .labels = {"A: " + result.mapping_a, "B: " + result.mapping_b},
                .columns = 2,
                .tile_width = job_a.render.width,
                .tile_height = job_a.render.height,
                .output = output_dir + "/side_by_side.mp4"});
  }
  return result;
}

std::string ChangesToMarkdown(const ComparisonResult& r) {
  std::string md = "# A/B: " + r.mapping_a + " vs " + r.mapping_b + "\n\n";
  md +=
      "| word | # | onset ms | clip A | clip B | stroke A ms | stroke B ms | B - A ms | band A | band B | changed |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const GestureChange& c : r.changes) {
    md += "| " + c.word + " | " + std::to_string(c.word_index) + " | " + FormatMs(c.word_onset_ms) + " | " +
          (c.clip_a.empty() ? "-" : c.clip_a) + " | " + (c.clip_b.empty() ? "-" : c.clip_b) + " | " +
          FormatMs(c.stroke_a_ms) + " | " + FormatMs(c.stroke_b_ms) + " | " + FormatMs(c.stroke_delta_ms, true) +
          " | " + (c.band_a.empty() ? "-" : c.band_a) + " | " + (c.band_b.empty() ? "-" : c.band_b) + " | " +
          (c.changed ? "yes" : "no") + " |\n";
  }
  md.append("\n").append(std::to_string(r.changed)).append(" of ").append(std::to_string(r.changes.size()));
  md.append(" gestures changed; A ").append(r.summary_a.pass ? "passes" : "FAILS");
  md.append(", B ").append(r.summary_b.pass ? "passes" : "FAILS").append(" the lenient band.\n");
  if (!r.remaps_a.empty() || !r.remaps_b.empty())
    md += "\nRemapped clips (listed under another emotion or bin than their metadata names):\n\n" +
          RemapLines("A", r.remaps_a, r.changes) + RemapLines("B", r.remaps_b, r.changes);
  if (HasBeats(r.summary_a) || HasBeats(r.summary_b))
    md += "\nBeat layer: A " + BeatLine(r.summary_a) + "; B " + BeatLine(r.summary_b) + ".\n";
  return md;
}

}  // namespace gesture::mapping
