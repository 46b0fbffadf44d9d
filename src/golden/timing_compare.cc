#include "golden/timing_compare.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "core/error.h"
#include "core/format.h"

namespace gesture::golden {
namespace {

using Key = std::pair<int, std::string>;  // (word_index, word)

}  // namespace

std::string TimingFinding::Describe() const {
  const std::string who = "'" + word + "' (word " + std::to_string(word_index) + ", clip " + clip + ")";
  switch (kind) {
    case Kind::kMoved:
      return who + ": " + field + " moved " + FormatSignedFixed(moved_ms, 1) + " ms (" + FormatFixed(golden_ms, 1) +
             " -> " + FormatFixed(actual_ms, 1) + "; tolerance " + FormatFixed(tolerance_ms, 1) + " ms)";
    case Kind::kAppeared:
      return who + ": gesture appeared (stroke at " + FormatFixed(actual_ms, 1) +
             " ms; the golden has no gesture here)";
    case Kind::kVanished:
      return who + ": gesture vanished (the golden's stroke was at " + FormatFixed(golden_ms, 1) + " ms)";
    case Kind::kClipChanged:
      return "'" + word + "' (word " + std::to_string(word_index) + "): clip changed " + golden_clip + " -> " + clip;
    case Kind::kVideoFailed: return "video: the delivered video failed its check: " + detail;
    case Kind::kBeatAppeared: return "beat at " + FormatFixed(actual_ms, 1) + " ms (" + clip + "): appeared";
    case Kind::kBeatVanished: return "beat at " + FormatFixed(golden_ms, 1) + " ms (" + clip + "): vanished";
    case Kind::kBeatAmplitude: return "beat at " + FormatFixed(actual_ms, 1) + " ms (" + clip + "): " + detail;
  }
  return who;
}

const char* TimingFindingKindName(TimingFinding::Kind kind) {
  using Kind = TimingFinding::Kind;
  switch (kind) {
    case Kind::kMoved: return "moved";
    case Kind::kAppeared: return "appeared";
    case Kind::kVanished: return "vanished";
    case Kind::kClipChanged: return "clip_changed";
    case Kind::kVideoFailed: return "video_failed";
    case Kind::kBeatAppeared: return "beat_appeared";
    case Kind::kBeatVanished: return "beat_vanished";
    case Kind::kBeatAmplitude: return "beat_amplitude";
  }
  return "moved";
}

// The beat layers (TimingReport::beats): a golden without beats accepts none; one with beats wants each within
// the tolerance in time and amplitude.
static void CompareBeats(const report::TimingReport& actual, const report::TimingReport& golden,
                         const TimingCompareParams& params, TimingComparison& out) {
  const std::vector<report::BeatRecord> none;
  const auto& gs = golden.beats ? *golden.beats : none;
  const auto& as = actual.beats ? *actual.beats : none;
  // Both lists are in time order: one pass, each golden beat taking the first unmatched beat within the tolerance
  // (linear, for the beats of a long utterance).
  std::vector<TimingFinding> found;
  auto appeared = [&](const report::BeatRecord& a) {
    found.push_back({.kind = TimingFinding::Kind::kBeatAppeared,
                     .word_index = a.word_index,
                     .clip = a.joint,
                     .actual_ms = a.time_ms,
                     .tolerance_ms = out.tolerance_ms});
  };
  auto within = [&](double a_ms, double g_ms) {
    return std::abs(std::round((a_ms - g_ms) * 10.0) / 10.0) <= out.tolerance_ms + 1e-9;
  };
  size_t next = 0;
  for (const report::BeatRecord& g : gs) {
    while (next < as.size() && as[next].time_ms < g.time_ms && !within(as[next].time_ms, g.time_ms))
      appeared(as[next++]);
    TimingFinding f{
        .word_index = g.word_index, .clip = g.joint, .golden_ms = g.time_ms, .tolerance_ms = out.tolerance_ms};
    if (next == as.size() || !within(as[next].time_ms, g.time_ms)) {
      f.kind = TimingFinding::Kind::kBeatVanished;
      found.push_back(f);
      continue;
    }
    const report::BeatRecord& a = as[next++];
    f.actual_ms = a.time_ms;
    f.moved_ms = a.time_ms - g.time_ms;
    const double limit = params.beat_amplitude_tolerance * std::abs(g.amplitude) + 1e-4;
    if (a.joint != g.joint || std::abs(a.amplitude - g.amplitude) > limit) {
      f.kind = TimingFinding::Kind::kBeatAmplitude;
      f.detail = "amplitude " + g.joint + " " + FormatNumber(g.amplitude, 4) + " -> " + a.joint + " " +
                 FormatNumber(a.amplitude, 4) + " (tolerance " + FormatNumber(limit, 3) + ")";
      found.push_back(f);
    }
  }
  while (next < as.size()) appeared(as[next++]);
  std::stable_sort(found.begin(), found.end(), [](const TimingFinding& a, const TimingFinding& b) {
    return std::max(a.golden_ms, a.actual_ms) < std::max(b.golden_ms, b.actual_ms);
  });
  out.findings.insert(out.findings.end(), found.begin(), found.end());
}

TimingComparison CompareTimings(const report::TimingReport& actual, const report::TimingReport& golden,
                                const TimingCompareParams& params) {
  TimingComparison out;
  out.tolerance_ms = params.tolerance_ms.value_or(golden.summary.frame_period_ms);
  if (!std::isfinite(out.tolerance_ms) || out.tolerance_ms < 0.0) {
    throw Error("golden.params",
                "tolerance must be a finite number of ms >= 0, got " + FormatFixed(out.tolerance_ms, 1),
                {.field = "tolerance_ms"});
  }
  // Gestures of each file by key, in file order (several on one word pair up in order).
  std::map<Key, std::vector<const report::MeasuredStroke*>> golden_by_key, actual_by_key;
  for (const auto& g : golden.gestures) golden_by_key[{g.planned.word_index, g.planned.word}].push_back(&g);
  for (const auto& g : actual.gestures) actual_by_key[{g.planned.word_index, g.planned.word}].push_back(&g);
  std::map<Key, bool> keys;
  for (const auto& [k, v] : golden_by_key) keys[k] = true;
  for (const auto& [k, v] : actual_by_key) keys[k] = true;

  const double tol = out.tolerance_ms;
  for (const auto& [key, unused] : keys) {
    const auto& gs = golden_by_key[key];
    const auto& as = actual_by_key[key];
    const size_t n = std::max(gs.size(), as.size());
    for (size_t i = 0; i < n; ++i) {
      TimingFinding f;
      f.word_index = key.first;
      f.word = key.second;
      f.tolerance_ms = tol;
      if (i >= gs.size()) {
        f.kind = TimingFinding::Kind::kAppeared;
        f.clip = as[i]->planned.clip;
        f.actual_ms = as[i]->sim_stroke_ms;
        out.findings.push_back(f);
        continue;
      }
      if (i >= as.size()) {
        f.kind = TimingFinding::Kind::kVanished;
        f.clip = gs[i]->planned.clip;
        f.golden_ms = gs[i]->sim_stroke_ms;
        out.findings.push_back(f);
        continue;
      }
      const report::MeasuredStroke& g = *gs[i];
      const report::MeasuredStroke& a = *as[i];
      ++out.matched;
      f.clip = a.planned.clip;
      if (a.planned.clip != g.planned.clip) {
        TimingFinding c = f;
        c.kind = TimingFinding::Kind::kClipChanged;
        c.golden_clip = g.planned.clip;
        out.findings.push_back(c);
      }
      auto moved = [&](const char* field, double golden_ms, double actual_ms) {
        // The files hold times rounded to 0.1 ms; compare with that resolution so a value exactly at the
        // tolerance is not a finding because of binary rounding.
        const double d = std::round((actual_ms - golden_ms) * 10.0) / 10.0;
        if (std::abs(d) <= tol + 1e-9) return;
        TimingFinding m = f;
        m.kind = TimingFinding::Kind::kMoved;
        m.field = field;
        m.golden_ms = golden_ms;
        m.actual_ms = actual_ms;
        m.moved_ms = d;
        out.findings.push_back(m);
      };
      moved("word_onset_ms", g.planned.word_onset_ms, a.planned.word_onset_ms);
      moved("start_ms", g.planned.start_ms, a.planned.start_ms);
      moved("planned_stroke_ms", g.planned.planned_stroke_ms, a.planned.planned_stroke_ms);
      moved("sim_stroke_ms", g.sim_stroke_ms, a.sim_stroke_ms);
      if (g.frame_stroke_ms && a.frame_stroke_ms) moved("frame_stroke_ms", *g.frame_stroke_ms, *a.frame_stroke_ms);
    }
  }
  CompareBeats(actual, golden, params, out);
  if (actual.video && !actual.video->pass && (!golden.video || golden.video->pass)) {
    TimingFinding f{.kind = TimingFinding::Kind::kVideoFailed};
    for (const std::string& failure : actual.video->failures) f.detail += (f.detail.empty() ? "" : "; ") + failure;
    out.findings.push_back(std::move(f));
  }
  return out;
}

}  // namespace gesture::golden
