#include "speech/mfa_json.h"

#include <gtest/gtest.h>

#include "support/error_id.h"

#include "core/error.h"
#include "speech/timings.h"
#include "speech/timings_json.h"

namespace gesture::speech {
namespace {

// The shape MFA 3.x writes with --output_format json (two tiers; silences as gaps or "" labels).
const char* kMfa = R"({
  "start": 0, "end": 2.31,
  "tiers": {
    "words": {"type": "interval", "entries": [[0.05, 0.21, "the"], [0.21, 0.62, "huge"], [0.62, 0.80, ""],
                                              [0.80, 1.19, "wave"], [1.19, 1.25, "<eps>"], [1.25, 1.90, "crashed"]]},
    "phones": {"type": "interval", "entries": [[0.05, 0.1, "DH"], [0.1, 0.21, "AH0"]]}
  }
})";

TEST(MfaJsonTest, ReadsTheWordTierInMillisecondsAndDropsSilences) {
  const ImportedTimings t = ParseTimingsJson(kMfa, "take.json");
  ASSERT_EQ(t.words.size(), 4u);
  EXPECT_EQ(t.words[0].word, "the");
  EXPECT_DOUBLE_EQ(t.words[0].start_ms, 50.0);
  EXPECT_DOUBLE_EQ(t.words[3].word == "crashed" ? t.words[3].end_ms : -1, 1900.0);
  EXPECT_DOUBLE_EQ(t.duration_ms, 2310.0);
  const TimedText timed = ResolveTimings(t, "The huge wave crashed");
  ASSERT_EQ(timed.words.size(), 4u);
  EXPECT_EQ(timed.words[1].text, "huge");
  EXPECT_DOUBLE_EQ(timed.words[2].start_ms, 800.0);
}

TEST(MfaJsonTest, TakesTheOneSpeakersTierAndRejectsSeveral) {
  const auto one = nlohmann::json::parse(
      R"({"tiers": {"anna - words": {"type": "interval", "entries": [[0.1, 0.4, "hello"]]},
                    "anna - phones": {"type": "interval", "entries": []}}})");
  EXPECT_EQ(ParseMfaJson(one, "a.json").words.at(0).word, "hello");
  const auto two =
      nlohmann::json::parse(R"({"tiers": {"anna - words": {"entries": []}, "ben - words": {"entries": []}}})");
  try {
    ParseMfaJson(two, "ab.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "timings.mfa");
    EXPECT_NE(std::string(e.what()).find("ben - words"), std::string::npos) << e.what();
  }
}

TEST(MfaJsonTest, BadEntriesNameTheTierAndIndex) {
  const auto bad = nlohmann::json::parse(R"({"tiers": {"words": {"entries": [[0.1, 0.4, "a"], [0.5, 0.3, "b"]]}}})");
  try {
    ParseMfaJson(bad, "bad.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "timings.mfa");
    EXPECT_NE(std::string(e.what()).find("bad.json: tiers.words.entries[1]"), std::string::npos) << e.what();
  }
  const auto no_words = nlohmann::json::parse(R"({"tiers": {"phones": {"entries": []}}})");
  EXPECT_THROW(ParseMfaJson(no_words, "p.json"), Error);
  const auto huge = nlohmann::json::parse(R"({"tiers": {"words": {"entries": [[0.1, 1e300, "a"]]}}})");
  EXPECT_THROW(ParseMfaJson(huge, "h.json"), Error);
}

TEST(MfaJsonTest, TheRecordingsEndIsCheckedNotIgnored) {
  for (const char* end : {"-1", "1e300", "\"2.3\""}) {
    const auto doc =
        nlohmann::json::parse(std::string(R"({"end": )") + end + R"(, "tiers": {"words": {"entries": []}}})");
    EXPECT_EQ(testing::ErrorWhat([&] { ParseMfaJson(doc, "m.json"); }),
              "[gesture.timings.mfa] m.json: end: expected the recording's end in seconds within [0, 86400], got " +
                  doc["end"].dump());
  }
}

}  // namespace
}  // namespace gesture::speech
