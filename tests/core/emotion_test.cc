#include "core/emotion.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace gesture {
namespace {

TEST(EmotionTest, RoundTripsEveryName) {
  for (Emotion e : kAllEmotions) EXPECT_EQ(ParseEmotion(EmotionName(e)), e);
}

TEST(EmotionTest, HappinessIsJoyAndCaseIsIgnored) {
  EXPECT_EQ(ParseEmotion("happiness"), Emotion::kJoy);
  EXPECT_EQ(ParseEmotion("Joy"), Emotion::kJoy);
  EXPECT_EQ(ParseEmotion("ANGER"), Emotion::kAnger);
}

TEST(EmotionTest, UnknownEmotionListsValidOnes) {
  try {
    ParseEmotion("love");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "emotion.unknown");
    EXPECT_EQ(e.message(),
              "unknown emotion 'love'; expected one of neutral, joy, sadness, anger, fear, surprise, disgust, "
              "contempt (happiness = joy)");
  }
}

}  // namespace
}  // namespace gesture
