#include "predictor/prediction_json.h"

#include "text/words.h"

namespace gesture::predictor {

nlohmann::json PredictionsToJson(const Predictor& predictor, Emotion emotion, std::string_view text,
                                 const std::vector<WordPrediction>& predictions) {
  return PredictionsToJson(predictor.name(), predictor.meaningful(), emotion, text, predictions);
}

nlohmann::json PredictionsToJson(const std::string& model_name, bool meaningful, Emotion emotion, std::string_view text,
                                 const std::vector<WordPrediction>& predictions,
                                 const std::vector<text::WordOverride>& overrides) {
  const auto words = text::SplitWords(text);
  nlohmann::json entries = nlohmann::json::array();
  for (const WordPrediction& p : predictions) {
    const auto& w = words.at(static_cast<size_t>(p.word_index));
    entries.push_back({{"index", p.word_index},
                       {"word", p.word},
                       {"char_begin", w.char_begin},
                       {"char_end", w.char_end},
                       {"placement_probability", p.placement_probability},
                       {"placement", p.placement},
                       {"intensity", p.intensity}});
    for (const text::WordOverride& o : overrides) {
      if (o.word_index != p.word_index) continue;
      nlohmann::json& entry = entries.back();
      entry["override"] = o.action == text::GestureAction::kPredicted ? "lead" : text::GestureActionName(o.action);
      if (!o.clip.empty()) entry["override_clip"] = o.clip;
      if (!o.bin.empty()) entry["override_bin"] = o.bin;
      if (o.lead_ms) entry["override_lead_ms"] = *o.lead_ms;
    }
  }
  return {{"model", model_name},
          {"meaningful", meaningful},
          {"emotion", std::string(EmotionName(emotion))},
          {"text", std::string(text)},
          {"words", std::move(entries)}};
}

}  // namespace gesture::predictor
