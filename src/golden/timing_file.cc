#include "golden/timing_file.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_util.h"
#include "core/file_util.h"

namespace gesture::golden {
namespace {

using nlohmann::json;

// Field readers that name the file and the field in every error.
struct Reader {
  const std::string& path;

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw Error("check.input", message, {.file = path, .field = field});
  }
  const json& Get(const json& object, const std::string& key, const std::string& field) const {
    auto it = object.find(key);
    if (it == object.end()) Fail(field, "required field is missing");
    return *it;
  }
  double Number(const json& object, const std::string& key, const std::string& prefix) const {
    const std::string field = prefix + key;
    const json& v = Get(object, key, field);
    if (!v.is_number()) Fail(field, "expected a number, got " + std::string(v.type_name()));
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(field, "expected a finite number");
    return d;
  }
  std::optional<double> OptionalNumber(const json& object, const std::string& key, const std::string& prefix) const {
    auto it = object.find(key);
    if (it == object.end() || it->is_null()) return std::nullopt;
    return Number(object, key, prefix);
  }
  int Integer(const json& object, const std::string& key, const std::string& prefix) const {
    const std::string field = prefix + key;
    const json& v = Get(object, key, field);
    if (!v.is_number_integer()) Fail(field, "expected an integer, got " + std::string(v.type_name()));
    return v.get<int>();
  }
  std::string String(const json& object, const std::string& key, const std::string& prefix) const {
    const std::string field = prefix + key;
    const json& v = Get(object, key, field);
    if (!v.is_string()) Fail(field, "expected a string, got " + std::string(v.type_name()));
    return v.get<std::string>();
  }
  bool Bool(const json& object, const std::string& key, const std::string& prefix) const {
    const std::string field = prefix + key;
    const json& v = Get(object, key, field);
    if (!v.is_boolean()) Fail(field, "expected true or false, got " + std::string(v.type_name()));
    return v.get<bool>();
  }
  const json& Object(const json& object, const std::string& key, const std::string& field) const {
    const json& v = Get(object, key, field);
    if (!v.is_object()) Fail(field, "expected an object, got " + std::string(v.type_name()));
    return v;
  }
};

Band ParseBand(const Reader& r, const std::string& name, const std::string& field) {
  if (name == "tight") return Band::kTight;
  if (name == "lenient") return Band::kLenient;
  if (name == "miss") return Band::kMiss;
  r.Fail(field, "expected \"tight\", \"lenient\" or \"miss\", got \"" + name + "\"");
}

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

}  // namespace

TimingFile ParseTimingFile(const std::string& text, const std::string& path) {
  const Reader r{path};
  const json doc = ParseJsonText(text, path, "check.input");  // syntax and 1e999 alike: file, line, column
  if (!doc.is_object()) r.Fail("", "expected a timing.json object with \"gestures\" and \"summary\"");
  TimingFile file;
  file.path = path;

  const json& summary = r.Object(doc, "summary", "summary");
  const json& bands = r.Object(summary, "bands", "summary.bands");
  const json& tight = r.Get(bands, "tight_ms", "summary.bands.tight_ms");
  if (!tight.is_array() || tight.size() != 2 || !tight[0].is_number() || !tight[1].is_number()) {
    r.Fail("summary.bands.tight_ms", "expected [min_ms, max_ms]");
  }
  file.bands.tight_min_ms = tight[0].get<double>();
  file.bands.tight_max_ms = tight[1].get<double>();
  file.bands.lenient_abs_ms = r.Number(bands, "lenient_abs_ms", "summary.bands.");
  if (!(file.bands.tight_min_ms <= file.bands.tight_max_ms)) r.Fail("summary.bands.tight_ms", "min must not exceed max");

  TimingFileSummary& s = file.summary;
  s.gestures = r.Integer(summary, "gestures", "summary.");
  s.tight = r.Integer(summary, "tight", "summary.");
  s.lenient = r.Integer(summary, "lenient", "summary.");
  s.miss = r.Integer(summary, "miss", "summary.");
  s.mean_delta_ms = r.Number(summary, "mean_delta_ms", "summary.");
  s.max_abs_delta_ms = r.Number(summary, "max_abs_delta_ms", "summary.");
  s.mean_sim_lag_ms = r.Number(summary, "mean_sim_lag_ms", "summary.");
  s.max_sim_frame_disagreement_ms = r.OptionalNumber(summary, "max_sim_frame_disagreement_ms", "summary.");
  s.frame_period_ms = r.Number(summary, "frame_period_ms", "summary.");
  if (!(s.frame_period_ms > 0.0)) r.Fail("summary.frame_period_ms", "expected a positive frame period");
  s.pass = r.Bool(summary, "pass", "summary.");
  s.has_sync = summary.contains("beat_consistency") || summary.contains("beat_align");
  for (auto [key, score] : {std::pair{"beat_consistency", &s.beat_consistency}, std::pair{"beat_align", &s.beat_align}}) {
    *score = r.OptionalNumber(summary, key, "summary.");
    if (*score && !(**score >= 0.0 && **score <= 1.0)) r.Fail(std::string("summary.") + key, "expected a score in [0, 1]");
  }
  if (summary.contains("sync_counts")) {
    const json& counts = r.Object(summary, "sync_counts", "summary.sync_counts");
    for (auto [key, count] : {std::pair{"audio_onsets", &s.audio_onsets}, std::pair{"bc_motion_beats", &s.bc_motion_beats},
                              std::pair{"beat_align_motion_beats", &s.beat_align_motion_beats},
                              std::pair{"joints", &s.sync_joints}}) {
      *count = r.Integer(counts, key, "summary.sync_counts.");
      if (*count < 0) r.Fail(std::string("summary.sync_counts.") + key, "expected a count >= 0");
    }
  }

  const json& gestures = r.Get(doc, "gestures", "gestures");
  if (!gestures.is_array()) r.Fail("gestures", "expected an array, got " + std::string(gestures.type_name()));
  for (size_t i = 0; i < gestures.size(); ++i) {
    const std::string prefix = "gestures[" + std::to_string(i) + "].";
    const json& g = gestures[i];
    if (!g.is_object()) r.Fail("gestures[" + std::to_string(i) + "]", "expected an object");
    GestureTiming t;
    t.word = r.String(g, "word", prefix);
    t.word_index = r.Integer(g, "word_index", prefix);
    if (t.word_index < 0) r.Fail(prefix + "word_index", "expected a word index >= 0");
    t.word_onset_ms = r.Number(g, "word_onset_ms", prefix);
    t.clip = r.String(g, "clip", prefix);
    t.stroke_joint = r.String(g, "stroke_joint", prefix);
    t.start_ms = r.Number(g, "start_ms", prefix);
    t.planned_stroke_ms = r.Number(g, "planned_stroke_ms", prefix);
    t.sim_stroke_ms = r.Number(g, "sim_stroke_ms", prefix);
    t.delta_ms = r.Number(g, "delta_ms", prefix);
    t.band = ParseBand(r, r.String(g, "band", prefix), prefix + "band");
    t.frame_stroke_ms = r.OptionalNumber(g, "frame_stroke_ms", prefix);
    t.frame_delta_ms = r.OptionalNumber(g, "frame_delta_ms", prefix);
    // The writer rounds every time to 0.1 ms, so delta_ms may differ from the difference of the rounded times
    // by up to 0.1 ms; its band must be the one the recorded limits give.
    const Band expected = Classify(t.delta_ms, file.bands);
    if (expected != t.band) {
      r.Fail(prefix + "band", "recorded band \"" + std::string(BandName(t.band)) + "\" but delta_ms " +
                                  Fmt(t.delta_ms) + " is \"" + std::string(BandName(expected)) +
                                  "\" under summary.bands");
    }
    file.gestures.push_back(std::move(t));
  }
  if (s.gestures != static_cast<int>(file.gestures.size())) {
    r.Fail("summary.gestures", "says " + std::to_string(s.gestures) + " gestures but \"gestures\" lists " +
                                   std::to_string(file.gestures.size()));
  }
  return file;
}

TimingFile ReadTimingFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw Error("check.read", "expected a timing.json file, got a folder", {.file = path});
  }
  std::string text;
  try {
    text = ReadFile(path);
  } catch (const Error& e) {
    throw Error("check.read", "cannot read the timing report (" + e.message() + ")", {.file = path});
  }
  return ParseTimingFile(text, path);
}

RequiredBand ParseRequiredBand(const std::string& name) {
  if (name == "tight") return RequiredBand::kTight;
  if (name == "lenient") return RequiredBand::kLenient;
  throw Error("cli.band", "expected tight or lenient, got '" + name + "'", {.field = "--band"});
}

std::string_view RequiredBandName(RequiredBand band) { return band == RequiredBand::kTight ? "tight" : "lenient"; }

std::vector<int> GesturesOutsideBand(const TimingFile& file, RequiredBand required) {
  std::vector<int> outside;
  for (size_t i = 0; i < file.gestures.size(); ++i) {
    const Band band = Classify(file.gestures[i].delta_ms, file.bands);
    const bool ok = band == Band::kTight || (required == RequiredBand::kLenient && band == Band::kLenient);
    if (!ok) outside.push_back(static_cast<int>(i));
  }
  return outside;
}

}  // namespace gesture::golden
