// The eight BEAT emotions. "happiness" (BEAT's name) and "joy" (the paper's) are the same emotion.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace gesture {

enum class Emotion { kNeutral, kJoy, kSadness, kAnger, kFear, kSurprise, kDisgust, kContempt };

inline constexpr std::array<Emotion, 8> kAllEmotions = {Emotion::kNeutral, Emotion::kJoy,     Emotion::kSadness,
                                                        Emotion::kAnger,   Emotion::kFear,    Emotion::kSurprise,
                                                        Emotion::kDisgust, Emotion::kContempt};

// Canonical lowercase name ("joy", never "happiness").
std::string_view EmotionName(Emotion emotion);

// Parses a name, case-insensitively; accepts "happiness" for joy. Throws Error "emotion.unknown" listing the
// valid names otherwise.
Emotion ParseEmotion(std::string_view name);

// "neutral, joy, sadness, anger, fear, surprise, disgust, contempt (happiness = joy)"
std::string ValidEmotionList();

}  // namespace gesture
