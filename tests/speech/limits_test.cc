#include "speech/limits.h"

#include <gtest/gtest.h>

#include "support/error_id.h"

namespace gesture::speech {
namespace {

TEST(LimitsTest, TextsOfUpToTheLimitsPass) {
  std::string text;
  for (size_t i = 0; i < kMaxWords; ++i) text += "a ";
  CheckTextLimits(text, "x.text", {});
  CheckTextLimits(std::string(kMaxWordBytes, 'w'), "x.text", {});
}

TEST(LimitsTest, MoreWordsOrLongerWordsAreRefusedNamingCountAndLimit) {
  std::string text;
  for (size_t i = 0; i <= kMaxWords; ++i) text += "a, ";
  EXPECT_EQ(testing::ErrorWhat([&] { CheckTextLimits(text, "x.text", {.field = "text"}); }),
            "[gesture.x.text] text: text has 10001 words; at most 10000 words are accepted in one utterance (split it "
            "into several)");
  EXPECT_EQ(testing::ErrorWhat([] { CheckTextLimits("ok " + std::string(257, 'w'), "x.text", {.field = "text"}); }),
            "[gesture.x.text] text: word 1 ('" + std::string(40, 'w') +
                "...') is 257 bytes long; at most 256 bytes per word are accepted");
}

}  // namespace
}  // namespace gesture::speech
