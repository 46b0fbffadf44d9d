#include "speech/mfa_json.h"

#include <cmath>

#include "core/error.h"
#include "core/utf8.h"

namespace gesture::speech {
namespace {

bool IsSilence(const std::string& label) {
  return label.empty() || label == "<eps>" || label == "sil" || label == "sp" || label == "spn";
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

bool IsMfaJson(const nlohmann::json& root) {
  return root.is_object() && root.contains("tiers") && root["tiers"].is_object();
}

ImportedTimings ParseMfaJson(const nlohmann::json& root, const std::string& file) {
  const nlohmann::json& tiers = root.at("tiers");
  std::string tier_name;
  if (tiers.contains("words")) {
    tier_name = "words";
  } else {
    for (const auto& [name, tier] : tiers.items()) {
      if (!EndsWith(name, " - words")) continue;
      if (!tier_name.empty()) {
        throw Error("timings.mfa",
                    "several speakers' word tiers ('" + tier_name + "', '" + name + "'); give one speaker's alignment",
                    {.file = file, .field = "tiers"});
      }
      tier_name = name;
    }
  }
  if (tier_name.empty()) {
    throw Error("timings.mfa", "no word tier: expected tiers.words (or one '<speaker> - words' tier)",
                {.file = file, .field = "tiers"});
  }
  const std::string field = "tiers." + tier_name + ".entries";
  const nlohmann::json& tier = tiers[tier_name];
  if (!tier.is_object() || !tier.contains("entries") || !tier["entries"].is_array()) {
    throw Error("timings.mfa", "expected an array of [start, end, label] entries", {.file = file, .field = field});
  }
  ImportedTimings out;
  out.file = file;
  out.words_field = field;
  const nlohmann::json& entries = tier["entries"];
  for (size_t i = 0; i < entries.size(); ++i) {
    const nlohmann::json& e = entries[i];
    const std::string where = field + "[" + std::to_string(i) + "]";
    if (!e.is_array() || e.size() != 3 || !e[0].is_number() || !e[1].is_number() || !e[2].is_string()) {
      throw Error("timings.mfa",
                  "expected [start_s, end_s, \"label\"], got " +
                      e.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                  {.file = file, .field = where});
    }
    const double start = e[0].get<double>(), end = e[1].get<double>();
    if (!std::isfinite(start) || !std::isfinite(end) || start < 0.0 || end < start || end > kMaxTimingSeconds) {
      throw Error("timings.mfa",
                  "times must be finite seconds with 0 <= start <= end <= 86400, got " +
                      e.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                  {.file = file, .field = where});
    }
    const std::string& label = e[2].get_ref<const std::string&>();
    if (const long bad = FirstInvalidUtf8Byte(label); bad >= 0)  // a document built in memory; parsed text is checked
      throw Error("timings.mfa", "label: " + InvalidUtf8Message(label, static_cast<size_t>(bad)),
                  {.file = file, .field = where});
    if (IsSilence(label)) continue;
    if (!out.words.empty() && start * 1000.0 + 1e-9 < out.words.back().start_ms) {
      throw Error("timings.mfa", "entries must be in time order", {.file = file, .field = where});
    }
    out.words.push_back({.word = label, .start_ms = start * 1000.0, .end_ms = end * 1000.0, .line = 0, .field = where});
  }
  if (root.contains("end")) {
    const nlohmann::json& e = root["end"];
    if (!e.is_number() || !std::isfinite(e.get<double>()) || e.get<double>() < 0.0 ||
        e.get<double>() > kMaxTimingSeconds)
      throw Error("timings.mfa",
                  "expected the recording's end in seconds within [0, 86400], got " +
                      e.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                  {.file = file, .field = "end"});
    out.duration_ms = e.get<double>() * 1000.0;
    out.duration_field = "end";
  }
  if (root.contains("start")) {
    const nlohmann::json& s = root["start"];
    if (!s.is_number() || !std::isfinite(s.get<double>()) || s.get<double>() < 0.0 ||
        s.get<double>() > kMaxTimingSeconds)
      throw Error("timings.mfa", "expected the recording's start in seconds within [0, 86400], got " + s.dump(),
                  {.file = file, .field = "start"});
    if (!out.duration_field.empty() && s.get<double>() * 1000.0 > out.duration_ms) {
      throw Error("timings.mfa",
                  "the recording starts (" + s.dump() + " s) after it ends (" + root["end"].dump() + " s)",
                  {.file = file, .field = "start"});
    }
  }
  CheckImportedTimings(out);
  return out;
}

}  // namespace gesture::speech
