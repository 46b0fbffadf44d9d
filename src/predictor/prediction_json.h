// The prediction document written by `gesture predict --json` and `gesture render` (prediction.json):
// {"model", "meaningful", "emotion", "text", "words": [{"index", "word", "char_begin", "char_end",
//   "placement_probability", "placement", "intensity"[, "override", "override_clip", "override_bin",
//   "override_lead_ms"]}]}. Format: docs/predictor.md ("prediction.json"); the override keys: docs/markup.md.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

#include "core/emotion.h"
#include "core/types.h"
#include "predictor/predictor.h"
#include "text/markup.h"

namespace gesture::predictor {

nlohmann::json PredictionsToJson(const Predictor& predictor, Emotion emotion, std::string_view text,
                                 const std::vector<WordPrediction>& predictions);
// Same document for predictions made earlier (or edited since) by the predictor named `model_name`. A word with an
// entry in `overrides` (the text's marks, already applied to `predictions` by schedule::ApplyOverrides) also gets
// "override" ("force", "none" or "lead") and the mark's "override_clip", "override_bin", "override_lead_ms".
nlohmann::json PredictionsToJson(const std::string& model_name, bool meaningful, Emotion emotion, std::string_view text,
                                 const std::vector<WordPrediction>& predictions,
                                 const std::vector<text::WordOverride>& overrides = {});

}  // namespace gesture::predictor
