#include "golden/check.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.h"

namespace gesture::golden {
namespace {

std::string Printf(const char* format, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

// Pads to `width` code points (printf pads bytes, which misaligns accented words).
std::string PadRight(const std::string& s, size_t width) {
  size_t points = 0;
  for (char c : s) points += (static_cast<unsigned char>(c) & 0xC0) == 0x80 ? 0 : 1;
  return points >= width ? s : s + std::string(width - points, ' ');
}

std::string BandRule(const report::TimingReport& f, report::RequiredBand band) {
  if (band == report::RequiredBand::kTight)
    return Printf("%.0f <= delta <= %.0f ms", f.bands.tight_min_ms, f.bands.tight_max_ms);
  return Printf("|delta| <= %.0f ms", f.bands.lenient_abs_ms);
}

}  // namespace

CheckResult RunCheck(const CheckParams& params) {
  CheckResult r;
  r.params = params;
  std::error_code ec;
  r.timing_path = std::filesystem::is_directory(params.input, ec)
                      ? (std::filesystem::path(params.input) / "timing.json").string()
                      : params.input;
  r.report = report::ReadTimingReport(r.timing_path);
  r.outside_band = report::GesturesOutsideBand(r.report, params.band);
  if (params.max_disagreement_ms && !(*params.max_disagreement_ms >= 0.0)) {
    throw Error("golden.params", "the largest sim/frame disagreement must be >= 0 ms",
                {.field = "max_disagreement_ms"});
  }
  r.max_disagreement_ms = params.max_disagreement_ms.value_or(report::DefaultMaxDisagreementMs(r.report));
  r.disagreeing = report::GesturesDisagreeing(r.report, r.max_disagreement_ms);
  if (!params.golden.empty()) {
    r.golden = report::ReadTimingReport(params.golden);
    r.comparison = CompareTimings(r.report, *r.golden, {.tolerance_ms = params.tolerance_ms});
  }
  return r;
}

std::string FormatGestureTable(const report::TimingReport& report) {
  std::string out = Printf("%4s  %s %s %9s %9s %9s %9s %8s  %s\n", "#", PadRight("word", 16).c_str(),
                           PadRight("clip", 14).c_str(), "onset", "planned", "sim", "frame", "delta", "band");
  for (const report::MeasuredStroke& g : report.gestures) {
    const report::PlannedStroke& p = g.planned;
    // A missing frame stroke shows its reason's first letters (docs/timing-checks.md, frame_reason).
    const std::string frame = g.frame_stroke_ms
                                  ? Printf("%9.1f", *g.frame_stroke_ms)
                                  : Printf("%9s", g.frame_reason.empty() ? "-" : g.frame_reason.substr(0, 9).c_str());
    out += Printf("%4d  %s %s %9.1f %9.1f %9.1f %s %+8.1f  %s\n", p.word_index, PadRight(p.word, 16).c_str(),
                  PadRight(p.clip, 14).c_str(), p.word_onset_ms, p.planned_stroke_ms, g.sim_stroke_ms, frame.c_str(),
                  g.delta_ms, std::string(report::BandName(g.band)).c_str());
  }
  return out;
}

std::string FormatSummary(const report::TimingReport& report) {
  const report::TimingSummary& s = report.summary;
  std::string out = Printf(
      "summary: %d gestures: %d tight, %d lenient, %d miss; mean delta %.1f ms, max |delta| %.1f ms, "
      "mean actuator lag %.1f ms",
      s.gestures, s.tight, s.lenient, s.miss, s.mean_delta_ms, s.max_abs_delta_ms, s.mean_sim_lag_ms);
  if (s.max_sim_frame_disagreement_ms)
    out += Printf(", sim/frame disagreement max %.1f ms", *s.max_sim_frame_disagreement_ms);
  out += "\n";
  if (s.sync) {
    // Informational (docs/timing-checks.md, "Synchrony metrics"): never part of the verdict.
    const report::SyncSummary& y = *s.sync;
    // With its chance level (files written before it have none): the score, the chance, and the lift over it.
    auto score = [](const std::optional<double>& v, const std::optional<double>& chance) {
      if (!v) return std::string("n/a");
      if (!chance) return Printf("%.3f", *v);
      // The lift of the figures as printed (timing.json holds them to 0.001), so the three add up.
      auto round3 = [](double x) { return std::round(x * 1000.0) / 1000.0; };
      return Printf("%.3f, chance %.3f, lift %+.3f", round3(*v), round3(*chance), report::LiftOverChance(*v, *chance));
    };
    out += Printf(
        "sync: beat consistency (BEAT/EMAGE BC) %s, BeatAlign (AIST++) %s; %d audio onsets, %d joint beats "
        "over %d joints, %d kinetic beats (not judged)\n",
        score(y.beat_consistency, y.beat_consistency_control).c_str(),
        score(y.beat_align, y.beat_align_control).c_str(), y.audio_onsets, y.bc_motion_beats, y.joints,
        y.beat_align_motion_beats);
  }
  return out;
}

std::string FormatVideo(const report::TimingReport& report) {
  if (!report.video) return "";
  const report::VideoCheck& v = *report.video;
  auto ms = [](const std::optional<double>& x) { return x ? Printf("%+.2f ms", *x) : std::string("n/a"); };
  std::string out = Printf("video: av offset %s, audio lag %s", ms(v.av_offset_ms).c_str(), ms(v.audio_lag_ms).c_str());
  if (v.audio_correlation) out += Printf(" (correlation %.3f)", *v.audio_correlation);
  return out + Printf(", %d of %d frames, %d stroke frames (worst diff %.2f, limit %.2f), %d of %d onsets: %s\n",
                      v.frames, v.expected_frames, v.stroke_frames, v.max_stroke_frame_diff, v.limits.stroke_frame_diff,
                      v.matched_onsets, v.speech_onsets, v.pass ? "PASS" : "FAIL");
}

std::vector<CheckFinding> CheckFindings(const CheckResult& r) {
  std::vector<CheckFinding> findings;
  auto about = [&](int i, const char* kind, std::string message) {
    const report::PlannedStroke& p = r.report.gestures[i].planned;
    findings.push_back({.kind = kind,
                        .gesture = i,
                        .word = p.word,
                        .word_index = p.word_index,
                        .clip = p.clip,
                        .message = std::move(message)});
  };
  const std::string band(report::RequiredBandName(r.params.band));
  for (int i : r.outside_band) {
    const report::MeasuredStroke& g = r.report.gestures[i];
    about(i, "outside_band",
          Printf("'%s' (word %d, clip %s): delta %+.1f ms is %s, outside the %s band (%s)", g.planned.word.c_str(),
                 g.planned.word_index, g.planned.clip.c_str(), g.delta_ms,
                 std::string(report::BandName(g.band)).c_str(), band.c_str(),
                 BandRule(r.report, r.params.band).c_str()));
  }
  for (int i : r.disagreeing) {
    const report::MeasuredStroke& g = r.report.gestures[i];
    about(i, "disagreement",
          Printf("'%s' (word %d, clip %s): the frames put the stroke at %.1f ms, the simulation at %.1f ms: "
                 "%.1f ms apart, more than %.1f ms",
                 g.planned.word.c_str(), g.planned.word_index, g.planned.clip.c_str(), *g.frame_stroke_ms,
                 g.sim_stroke_ms, std::abs(*g.frame_stroke_ms - g.sim_stroke_ms), r.max_disagreement_ms));
  }
  if (r.video_failed()) {
    for (const std::string& failure : r.report.video->failures)
      findings.push_back({.kind = "video", .message = "video: " + failure});
  }
  if (r.comparison) {
    for (const TimingFinding& f : r.comparison->findings) {
      // The video's own failures are listed above.
      if (f.kind == TimingFinding::Kind::kVideoFailed) continue;
      findings.push_back({.kind = TimingFindingKindName(f.kind),
                          .word = f.word,
                          .word_index = f.word_index,
                          .clip = f.clip,
                          .message = f.Describe()});
    }
  }
  return findings;
}

std::string FormatCheck(const CheckResult& r) {
  std::string out = "timing " + r.timing_path + "\n";
  out += FormatGestureTable(r.report);
  out += FormatSummary(r.report);
  out += FormatVideo(r.report);
  int measured = 0;
  for (const report::MeasuredStroke& g : r.report.gestures) measured += g.frame_stroke_ms ? 1 : 0;
  if (measured > 0 || r.report.summary.frames_unmeasured > 0) {
    out +=
        Printf("witnesses (frame vs simulation, at most %.1f ms apart): %d measured, %d without a frame stroke: %s\n",
               r.max_disagreement_ms, measured, r.report.summary.frames_unmeasured,
               r.disagreeing.empty() ? "PASS" : Printf("FAIL, %zu apart", r.disagreeing.size()).c_str());
  }
  const std::string band(report::RequiredBandName(r.params.band));
  out += Printf("band %s (%s): %s\n", band.c_str(), BandRule(r.report, r.params.band).c_str(),
                r.outside_band.empty() ? "PASS" : Printf("FAIL, %zu outside", r.outside_band.size()).c_str());
  if (r.comparison) {
    out += Printf("golden %s: %d matched, %zu findings (tolerance %.1f ms): %s\n", r.params.golden.c_str(),
                  r.comparison->matched, r.comparison->findings.size(), r.comparison->tolerance_ms,
                  r.comparison->ok() ? "PASS" : "FAIL");
  }
  for (const CheckFinding& finding : CheckFindings(r)) out += "FAIL " + finding.message + "\n";
  if (r.pass()) return out + "result: PASS\n";
  std::string why;
  if (!r.outside_band.empty()) why = Printf("%zu outside the %s band", r.outside_band.size(), band.c_str());
  if (!r.disagreeing.empty()) {
    why += (why.empty() ? "" : ", ") + Printf("%zu sim/frame disagreements", r.disagreeing.size());
  }
  if (r.video_failed()) why += std::string(why.empty() ? "" : ", ") + "video check failed";
  if (r.comparison && !r.comparison->ok()) {
    why += (why.empty() ? "" : ", ") + Printf("%zu golden findings", r.comparison->findings.size());
  }
  return out + "result: FAIL (" + why + ")\n";
}

}  // namespace gesture::golden
