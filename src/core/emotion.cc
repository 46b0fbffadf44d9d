#include "core/emotion.h"

#include <algorithm>
#include <cctype>

#include "core/error.h"

namespace gesture {

std::string_view EmotionName(Emotion emotion) {
  switch (emotion) {
    case Emotion::kNeutral: return "neutral";
    case Emotion::kJoy: return "joy";
    case Emotion::kSadness: return "sadness";
    case Emotion::kAnger: return "anger";
    case Emotion::kFear: return "fear";
    case Emotion::kSurprise: return "surprise";
    case Emotion::kDisgust: return "disgust";
    case Emotion::kContempt: return "contempt";
  }
  return "neutral";
}

std::string ValidEmotionList() {
  std::string out;
  for (Emotion e : kAllEmotions) {
    if (!out.empty()) out += ", ";
    out += EmotionName(e);
  }
  return out + " (happiness = joy)";
}

Emotion ParseEmotion(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "happiness") return Emotion::kJoy;
  for (Emotion e : kAllEmotions) {
    if (lower == EmotionName(e)) return e;
  }
  throw Error("emotion.unknown", "unknown emotion '" + std::string(name) + "'; expected one of " + ValidEmotionList());
}

}  // namespace gesture
