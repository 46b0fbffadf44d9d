#include "report/timing_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/file_util.h"
#include "core/format.h"
#include "core/json_reader.h"
#include "core/json_util.h"

namespace gesture::report {
namespace {

using nlohmann::json;

constexpr const char* kInput = "report.input";

double Round1(double v) { return std::round(v * 10.0) / 10.0; }
json Round3OrNull(const std::optional<double>& v) { return v ? json(std::round(*v * 1000.0) / 1000.0) : json(); }
json Round1OrNull(const std::optional<double>& v) { return v ? json(Round1(*v)) : json(); }

BandLimits ReadBands(const JsonReader& r, const json& summary) {
  const json& bands = r.Object(summary, "bands", "summary");
  const json& tight = r.Get(bands, "tight_ms", "summary.bands");
  if (!tight.is_array() || tight.size() != 2 || !tight[0].is_number() || !tight[1].is_number()) {
    r.Fail("summary.bands.tight_ms", "expected [min_ms, max_ms]");
  }
  BandLimits limits;
  limits.tight_min_ms = tight[0].get<double>();
  limits.tight_max_ms = tight[1].get<double>();
  if (!std::isfinite(limits.tight_min_ms) || !std::isfinite(limits.tight_max_ms)) {
    r.Fail("summary.bands.tight_ms", "expected finite numbers");
  }
  limits.lenient_abs_ms = r.Number(bands, "lenient_abs_ms", "summary.bands");
  if (!(limits.tight_min_ms <= limits.tight_max_ms)) r.Fail("summary.bands.tight_ms", "min must not exceed max");
  return limits;
}

// Any of these in the summary makes it a report with synchrony fields.
constexpr std::array kSyncKeys = {"beat_consistency", "beat_align", "beat_consistency_control", "beat_align_control",
                                  "sync_counts",      "beats",      "beats_per_second"};

std::optional<SyncSummary> ReadSync(const JsonReader& r, const json& summary) {
  const bool any = std::ranges::any_of(kSyncKeys, [&summary](const char* key) { return summary.contains(key); });
  if (!any) return std::nullopt;
  SyncSummary sync;
  for (auto [key, score] :
       {std::pair{"beat_consistency", &sync.beat_consistency}, std::pair{"beat_align", &sync.beat_align},
        std::pair{"beat_consistency_control", &sync.beat_consistency_control},
        std::pair{"beat_align_control", &sync.beat_align_control}}) {
    *score = r.OptionalNumber(summary, key, "summary");
    if (*score && !(**score >= 0.0 && **score <= 1.0)) r.Fail(JsonField("summary", key), "expected a score in [0, 1]");
  }
  if (summary.contains("sync_counts")) {
    const json& counts = r.Object(summary, "sync_counts", "summary");
    for (auto [key, count] :
         {std::pair{"audio_onsets", &sync.audio_onsets}, std::pair{"bc_motion_beats", &sync.bc_motion_beats},
          std::pair{"beat_align_motion_beats", &sync.beat_align_motion_beats}, std::pair{"joints", &sync.joints}}) {
      *count = r.Integer(counts, key, "summary.sync_counts");
      if (*count < 0) r.Fail(JsonField("summary.sync_counts", key), "expected a count >= 0");
    }
  }
  if (r.Find(summary, "beats") != nullptr) {
    sync.beats = r.Integer(summary, "beats", "summary");
    if (*sync.beats < 0) r.Fail("summary.beats", "expected a count >= 0");
  }
  sync.beats_per_second = r.OptionalNumber(summary, "beats_per_second", "summary");
  if (sync.beats_per_second && !(*sync.beats_per_second >= 0.0)) {
    r.Fail("summary.beats_per_second", "expected a rate >= 0");
  }
  return sync;
}

TimingSummary ReadSummary(const JsonReader& r, const json& summary) {
  TimingSummary s;
  s.gestures = r.Integer(summary, "gestures", "summary");
  s.tight = r.Integer(summary, "tight", "summary");
  s.lenient = r.Integer(summary, "lenient", "summary");
  s.miss = r.Integer(summary, "miss", "summary");
  s.mean_delta_ms = r.Number(summary, "mean_delta_ms", "summary");
  s.max_abs_delta_ms = r.Number(summary, "max_abs_delta_ms", "summary");
  s.mean_sim_lag_ms = r.Number(summary, "mean_sim_lag_ms", "summary");
  s.max_sim_frame_disagreement_ms = r.OptionalNumber(summary, "max_sim_frame_disagreement_ms", "summary");
  if (r.Find(summary, "frames_unmeasured") != nullptr) {
    s.frames_unmeasured = r.Integer(summary, "frames_unmeasured", "summary");
    if (s.frames_unmeasured < 0) r.Fail("summary.frames_unmeasured", "expected a count >= 0");
  }
  s.frame_period_ms = r.Number(summary, "frame_period_ms", "summary");
  if (!(s.frame_period_ms > 0.0)) r.Fail("summary.frame_period_ms", "expected a positive frame period");
  s.pass = r.Bool(summary, "pass", "summary");
  s.sync = ReadSync(r, summary);
  return s;
}

MeasuredStroke ReadGesture(const JsonReader& r, const json& g, const std::string& path, const BandLimits& bands) {
  if (!g.is_object()) r.Fail(path, "expected an object");
  MeasuredStroke m;
  PlannedStroke& p = m.planned;
  p.word = r.String(g, "word", path);
  p.word_index = r.Integer(g, "word_index", path);
  if (p.word_index < 0) r.Fail(JsonField(path, "word_index"), "expected a word index >= 0");
  p.word_onset_ms = r.Number(g, "word_onset_ms", path);
  p.clip = r.String(g, "clip", path);
  p.stroke_joint = r.String(g, "stroke_joint", path);
  p.start_ms = r.Number(g, "start_ms", path);
  p.planned_stroke_ms = r.Number(g, "planned_stroke_ms", path);
  m.sim_stroke_ms = r.Number(g, "sim_stroke_ms", path);
  m.delta_ms = r.Number(g, "delta_ms", path);
  const std::string band = r.String(g, "band", path);
  const std::optional<Band> parsed = BandFromName(band);
  if (!parsed) r.Fail(JsonField(path, "band"), "expected \"tight\", \"lenient\" or \"miss\", got \"" + band + "\"");
  m.band = *parsed;
  m.frame_stroke_ms = r.OptionalNumber(g, "frame_stroke_ms", path);
  m.frame_delta_ms = r.OptionalNumber(g, "frame_delta_ms", path);
  if (!m.frame_stroke_ms) m.frame_reason = r.OptionalString(g, "frame_reason", path);
  // The writer rounds every time to 0.1 ms, so delta_ms may differ from the difference of the rounded times by up
  // to 0.1 ms; its band must be the one the recorded limits give.
  const Band expected = Classify(m.delta_ms, bands);
  if (expected != m.band) {
    r.Fail(JsonField(path, "band"), "recorded band \"" + std::string(BandName(m.band)) + "\" but delta_ms " +
                                        FormatFixed(m.delta_ms, 1) + " is \"" + std::string(BandName(expected)) +
                                        "\" under summary.bands");
  }
  return m;
}

double Round2(double v) { return std::round(v * 100.0) / 100.0 + 0.0; }  // + 0.0: no "-0.0"
json Round2OrNull(const std::optional<double>& v) { return v ? json(Round2(*v)) : json(); }

json VideoCheckToJson(const VideoCheck& v) {
  return {{"pass", v.pass},
          {"av_offset_ms", Round2OrNull(v.av_offset_ms)},
          {"audio_lag_ms", Round2OrNull(v.audio_lag_ms)},
          {"audio_correlation", Round3OrNull(v.audio_correlation)},
          {"frames", v.frames},
          {"expected_frames", v.expected_frames},
          {"stroke_frames_match", v.stroke_frames_match},
          {"stroke_frames", v.stroke_frames},
          {"max_stroke_frame_diff", Round2(v.max_stroke_frame_diff)},
          {"audio_onsets_match", v.audio_onsets_match},
          {"speech_onsets", v.speech_onsets},
          {"matched_onsets", v.matched_onsets},
          {"limits",
           {{"av_offset_ms", v.limits.av_offset_ms},
            {"audio_lag_ms", v.limits.audio_lag_ms},
            {"stroke_frame_diff", v.limits.stroke_frame_diff},
            {"onset_tolerance_ms", Round2(v.limits.onset_tolerance_ms)},
            {"onset_match", v.limits.onset_match}}},
          {"failures", v.failures}};
}

VideoCheck ReadVideoCheck(const JsonReader& r, const json& doc) {
  const json& section = r.Object(doc, "video", "");
  VideoCheck v;
  v.pass = r.Bool(section, "pass", "video");
  v.av_offset_ms = r.OptionalNumber(section, "av_offset_ms", "video");
  v.audio_lag_ms = r.OptionalNumber(section, "audio_lag_ms", "video");
  v.audio_correlation = r.OptionalNumber(section, "audio_correlation", "video");
  if (v.audio_correlation && !(*v.audio_correlation >= -1.0 && *v.audio_correlation <= 1.0)) {
    r.Fail("video.audio_correlation", "expected a correlation in [-1, 1]");
  }
  for (auto [key, count] : {std::pair{"frames", &v.frames}, std::pair{"expected_frames", &v.expected_frames},
                            std::pair{"stroke_frames", &v.stroke_frames}, std::pair{"speech_onsets", &v.speech_onsets},
                            std::pair{"matched_onsets", &v.matched_onsets}}) {
    *count = r.Integer(section, key, "video");
    if (*count < 0) r.Fail(JsonField("video", key), "expected a count >= 0");
  }
  if (v.matched_onsets > v.speech_onsets) {
    r.Fail("video.matched_onsets", "says " + std::to_string(v.matched_onsets) + " matched of " +
                                       std::to_string(v.speech_onsets) + " speech onsets");
  }
  v.stroke_frames_match = r.Bool(section, "stroke_frames_match", "video");
  v.max_stroke_frame_diff = r.Number(section, "max_stroke_frame_diff", "video");
  v.audio_onsets_match = r.Bool(section, "audio_onsets_match", "video");
  const json& limits = r.Object(section, "limits", "video");
  v.limits.av_offset_ms = r.Number(limits, "av_offset_ms", "video.limits");
  v.limits.audio_lag_ms = r.Number(limits, "audio_lag_ms", "video.limits");
  v.limits.stroke_frame_diff = r.Number(limits, "stroke_frame_diff", "video.limits");
  v.limits.onset_tolerance_ms = r.Number(limits, "onset_tolerance_ms", "video.limits");
  v.limits.onset_match = r.Number(limits, "onset_match", "video.limits");
  const json& failures = r.Array(section, "failures", "video");
  for (size_t i = 0; i < failures.size(); ++i) {
    if (!failures[i].is_string()) r.Fail(JsonField("video.failures", i), "expected a string");
    v.failures.push_back(failures[i].get<std::string>());
  }
  if (v.pass != v.failures.empty()) {
    r.Fail("video.pass", v.pass ? "is true but failures are listed" : "is false but no failure is listed");
  }
  return v;
}

}  // namespace

bool TimingReportPasses(const TimingReport& report) {
  return report.summary.miss == 0 && (!report.video || report.video->pass);
}

json TimingReportToJson(const TimingReport& report) {
  json gestures = json::array();
  for (const MeasuredStroke& m : report.gestures) {
    gestures.push_back({{"word", m.planned.word},
                        {"word_index", m.planned.word_index},
                        {"word_onset_ms", Round1(m.planned.word_onset_ms)},
                        {"clip", m.planned.clip},
                        {"stroke_joint", m.planned.stroke_joint},
                        {"start_ms", Round1(m.planned.start_ms)},
                        {"planned_stroke_ms", Round1(m.planned.planned_stroke_ms)},
                        {"sim_stroke_ms", Round1(m.sim_stroke_ms)},
                        {"delta_ms", Round1(m.delta_ms)},
                        {"band", BandName(m.band)},
                        {"frame_stroke_ms", Round1OrNull(m.frame_stroke_ms)},
                        {"frame_delta_ms", m.frame_stroke_ms ? Round1OrNull(m.frame_delta_ms) : json()}});
    if (!m.frame_stroke_ms && !m.frame_reason.empty()) gestures.back()["frame_reason"] = m.frame_reason;
  }
  const TimingSummary& s = report.summary;
  json summary = {{"gestures", s.gestures},
                  {"tight", s.tight},
                  {"lenient", s.lenient},
                  {"miss", s.miss},
                  {"mean_delta_ms", Round1(s.mean_delta_ms)},
                  {"max_abs_delta_ms", Round1(s.max_abs_delta_ms)},
                  {"mean_sim_lag_ms", Round1(s.mean_sim_lag_ms)},
                  {"max_sim_frame_disagreement_ms", Round1OrNull(s.max_sim_frame_disagreement_ms)},
                  {"frames_unmeasured", s.frames_unmeasured},
                  {"frame_period_ms", Round1(s.frame_period_ms)},
                  {"pass", s.pass},
                  {"bands",
                   {{"tight_ms", {report.bands.tight_min_ms, report.bands.tight_max_ms}},
                    {"lenient_abs_ms", report.bands.lenient_abs_ms}}}};
  if (s.sync) {
    summary["beat_consistency"] = Round3OrNull(s.sync->beat_consistency);
    summary["beat_align"] = Round3OrNull(s.sync->beat_align);
    summary["beat_consistency_control"] = Round3OrNull(s.sync->beat_consistency_control);
    summary["beat_align_control"] = Round3OrNull(s.sync->beat_align_control);
    summary["sync_counts"] = {{"audio_onsets", s.sync->audio_onsets},
                              {"bc_motion_beats", s.sync->bc_motion_beats},
                              {"beat_align_motion_beats", s.sync->beat_align_motion_beats},
                              {"joints", s.sync->joints}};
    if (s.sync->beats) summary["beats"] = *s.sync->beats;
    if (s.sync->beats_per_second) summary["beats_per_second"] = Round2(*s.sync->beats_per_second);
  }
  json doc = {{"gestures", std::move(gestures)}, {"summary", std::move(summary)}};
  if (report.video) doc["video"] = VideoCheckToJson(*report.video);
  if (report.beats) {
    json beats = json::array();
    for (const BeatRecord& b : *report.beats)
      beats.push_back({{"time_ms", Round1(b.time_ms)},
                       {"amplitude", std::round(b.amplitude * 1e6) / 1e6},
                       {"joint", b.joint},
                       {"source", b.source},
                       {"word_index", b.word_index}});
    doc["beats"] = std::move(beats);
  }
  return doc;
}

static std::vector<BeatRecord> ReadBeats(const JsonReader& r, const json& doc) {
  const json& beats = r.Array(doc, "beats", "");
  std::vector<BeatRecord> out;
  for (size_t i = 0; i < beats.size(); ++i) {
    const std::string field = JsonField("beats", i);
    if (!beats[i].is_object()) r.Fail(field, "expected a beat object");
    BeatRecord b;
    b.time_ms = r.Number(beats[i], "time_ms", field);
    if (b.time_ms < 0.0) r.Fail(JsonField(field, "time_ms"), "expected a time >= 0");
    b.amplitude = r.Number(beats[i], "amplitude", field);
    b.joint = r.String(beats[i], "joint", field);
    if (b.joint.empty()) r.Fail(JsonField(field, "joint"), "expected a joint name");
    b.source = r.String(beats[i], "source", field);
    if (b.source != "onset" && b.source != "stress" && b.source != "word")
      r.Fail(JsonField(field, "source"), "expected \"onset\", \"stress\" or \"word\"");
    b.word_index = r.Integer(beats[i], "word_index", field);
    if (b.word_index < -1) r.Fail(JsonField(field, "word_index"), "expected a word index, or -1 in a pause");
    out.push_back(std::move(b));
  }
  return out;
}

double LiftOverChance(double score, double chance) {
  auto round3 = [](double x) { return std::round(x * 1000.0) / 1000.0; };
  const double lift = round3(round3(score) - round3(chance));
  return lift == 0.0 ? 0.0 : lift;  // "+0.000", never "-0.000"
}

TimingReport TimingReportFromJson(const json& doc, const std::string& file) {
  const JsonReader r(file, kInput);
  if (!doc.is_object()) r.Fail("", "expected a timing.json object with \"gestures\" and \"summary\"");
  TimingReport report;
  const json& summary = r.Object(doc, "summary", "");
  report.bands = ReadBands(r, summary);
  report.summary = ReadSummary(r, summary);
  const json& gestures = r.Array(doc, "gestures", "");
  for (size_t i = 0; i < gestures.size(); ++i) {
    report.gestures.push_back(ReadGesture(r, gestures[i], JsonField("gestures", i), report.bands));
  }
  if (report.summary.gestures != static_cast<int>(report.gestures.size())) {
    r.Fail("summary.gestures", "says " + std::to_string(report.summary.gestures) + " gestures but \"gestures\" lists " +
                                   std::to_string(report.gestures.size()));
  }
  if (doc.contains("video")) report.video = ReadVideoCheck(r, doc);
  if (doc.contains("beats")) report.beats = ReadBeats(r, doc);
  return report;
}

TimingReport ParseTimingReport(const std::string& text, const std::string& file) {
  return TimingReportFromJson(ParseJsonText(text, file, kInput), file);
}

std::string ReadReportFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw Error("report.read", "expected a file with the " + what + ", got a folder", {.file = path});
  }
  try {
    return ReadFile(path);
  } catch (const Error& e) {
    throw Error("report.read", "cannot read the " + what + " (" + e.message() + ")", {.file = path});
  }
}

TimingReport ReadTimingReport(const std::string& path) {
  return ParseTimingReport(ReadReportFile(path, "timing report"), path);
}

std::vector<int> GesturesOutsideBand(const TimingReport& report, RequiredBand required) {
  std::vector<int> outside;
  for (size_t i = 0; i < report.gestures.size(); ++i) {
    if (!Reaches(Classify(report.gestures[i].delta_ms, report.bands), required)) outside.push_back(static_cast<int>(i));
  }
  return outside;
}

std::vector<int> GesturesDisagreeing(const TimingReport& report, double max_ms) {
  std::vector<int> disagreeing;
  for (size_t i = 0; i < report.gestures.size(); ++i) {
    const MeasuredStroke& m = report.gestures[i];
    if (m.frame_stroke_ms && std::abs(*m.frame_stroke_ms - m.sim_stroke_ms) > max_ms) {
      disagreeing.push_back(static_cast<int>(i));
    }
  }
  return disagreeing;
}

}  // namespace gesture::report
