// Montreal Forced Aligner JSON output (`mfa align ... --output_format json`, MFA 3.x):
//   {"start": 0.0, "end": 3.2, "tiers": {"words": {"type": "interval", "entries": [[0.12, 0.45, "the"], ...]},
//                                         "phones": {...}}}
// Times are seconds. The word tier is "words", or the one tier named "<speaker> - words" (MFA names tiers per
// speaker when a file has several; then the file must hold exactly one such tier). Entries labelled "", "<eps>",
// "sil", "sp" or "spn" are silences or noise and are dropped. Format notes: docs/timings-format.md.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "speech/timings.h"

namespace gesture::speech {

// True when the parsed JSON looks like MFA output (an object with a "tiers" object).
bool IsMfaJson(const nlohmann::json& root);

// Throws Error "timings.mfa" naming the file, the tier, the entry index and what is wrong.
ImportedTimings ParseMfaJson(const nlohmann::json& root, const std::string& file);

}  // namespace gesture::speech
