// A transparent lexical baseline predictor: documented word rules, no training (docs/predictor.md).
//
// Usage:
//   auto baseline = gesture::predictor::MakeLexicalBaseline();
//   auto predictions = baseline->Predict("A huge wave crashed", gesture::Emotion::kFear);
//
// Rules, per word (normalized; also tried with the suffix -s, -es, -ed, -ing, -ly stripped):
//   class       | how it is found                                           | base P | strength
//   depictive   | built-in size/shape/motion/space list, Empath shape_and_size, movement | 0.80 | 1.0
//   concrete    | Empath imageable categories (body, vehicle, animal, tool, weapon, ...) | 0.60 | 0.8
//   content     | any other word of >= 3 letters that is not a function word            | 0.30 | 0.5
//   function    | built-in function-word list, or shorter words, or digits              | 0.05 | 0.2
// Emotion arousal a (anger 0.9, fear 0.85, surprise 0.85, joy 0.7, disgust 0.6, contempt 0.5, neutral 0.35,
// sadness 0.25): placement_probability = min(1, base * (0.75 + 0.5 a)); intensity = strength * (0.4 + 0.6 a);
// placement = probability >= threshold (0.5).
#pragma once

#include <memory>
#include <string>

#include "core/emotion.h"
#include "predictor/predictor.h"

namespace gesture::predictor {

struct LexicalBaselineParams {
  std::string empath_path;  // empty: DataPath("models/lexicon/empath/categories.tsv")
  double threshold = 0.5;
};

enum class WordClass { kDepictive, kConcrete, kContent, kFunction };

// Error "lexicon.read" when the Empath file is missing or malformed (with line).
std::unique_ptr<Predictor> MakeLexicalBaseline(LexicalBaselineParams params = {});

// The arousal value the baseline uses for an emotion (0..1).
double EmotionArousal(Emotion emotion);

}  // namespace gesture::predictor
