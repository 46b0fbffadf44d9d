// The prediction document written by `gesture predict --json` and `gesture render` (prediction.json):
// {"model", "meaningful", "emotion", "text", "words": [{"index", "word", "char_begin", "char_end",
//   "placement_probability", "placement", "intensity"}]}. Format: docs/predictor.md ("prediction.json").
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

#include "core/emotion.h"
#include "core/types.h"
#include "predictor/predictor.h"

namespace gesture::predictor {

nlohmann::json PredictionsToJson(const Predictor& predictor, Emotion emotion, std::string_view text,
                                 const std::vector<WordPrediction>& predictions);
// Same document for predictions made earlier (or edited since) by the predictor named `model_name`.
nlohmann::json PredictionsToJson(const std::string& model_name, bool meaningful, Emotion emotion,
                                 std::string_view text, const std::vector<WordPrediction>& predictions);

}  // namespace gesture::predictor
