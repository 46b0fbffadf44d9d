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

// Issue 25: MFA output is checked like every other timings format.
nlohmann::json Mfa(const std::string& entries, const std::string& end = "2") {
  return nlohmann::json::parse(R"({"start": 0, "end": )" + end + R"(, "tiers": {"words": {"entries": [)" + entries +
                               "]}}}");
}

TEST(MfaJsonTest, InvalidUtf8InALabelIsRefused) {
  const std::string bytes =
      "{\"end\": 2, \"tiers\": {\"words\": {\"entries\": [[0, 0.5, \"ok\"], [0.5, 1, \"\xED\xA0\x80\"]]}}}";
  EXPECT_EQ(testing::ErrorWhat([&] { ParseTimingsJson(bytes, "m.json"); }),
            "[gesture.timings.json] m.json:1:70: tiers.words.entries[1][2]: invalid UTF-8 at byte 69 (a UTF-16 "
            "surrogate); a JSON file must be UTF-8 text");
  nlohmann::json doc = Mfa(R"([0, 0.5, "ok"], [0.5, 1, "x"])");
  doc["tiers"]["words"]["entries"][1][2] = std::string("b\xC0\x80");  // built in memory, not parsed
  EXPECT_EQ(testing::ErrorWhat([&] { ParseMfaJson(doc, "mem.json"); }),
            "[gesture.timings.mfa] mem.json: tiers.words.entries[1]: label: invalid UTF-8 at byte 1 (an overlong "
            "encoding)");
}

TEST(MfaJsonTest, OnlySilencesAreRefused) {
  EXPECT_EQ(
      testing::ErrorWhat([] { ParseMfaJson(Mfa(R"([0, 0.5, "sil"], [0.5, 1, "<eps>"], [1, 2, ""])"), "s.json"); }),
      "[gesture.timings.no_words] s.json: tiers.words.entries: the file has no words (none, or only silences "
      "and empty labels); there is nothing to time gestures to");
  EXPECT_EQ(testing::ErrorId([] { ParseMfaJson(Mfa(""), "e.json"); }), "timings.no_words");
}

TEST(MfaJsonTest, AWordEndingAfterTheRecordingIsRefused) {
  EXPECT_EQ(testing::ErrorWhat([] { ParseMfaJson(Mfa(R"([0, 0.5, "hello"], [0.5, 7.3, "world"])", "1"), "e.json"); }),
            "[gesture.timings.duration] e.json: tiers.words.entries[1]: word 'world' ends at 7300 ms, after the "
            "recording's end (end = 1000 ms); every word must end within the recording (tolerance 1 ms)");
}

TEST(MfaJsonTest, OverlappingWordsAreRefused) {
  EXPECT_EQ(testing::ErrorWhat([] { ParseMfaJson(Mfa(R"([0, 0.5, "hello"], [0.3, 1, "world"])"), "o.json"); }),
            "[gesture.timings.overlap] o.json: tiers.words.entries[1]: word 'world' starts at 300 ms, before the "
            "previous word 'hello' (tiers.words.entries[0]) ends at 500 ms; words must not overlap (tolerance 1 ms)");
}

TEST(MfaJsonTest, ReversedNegativeTimesAndAStartAfterTheEndAreRefused) {
  EXPECT_EQ(testing::ErrorWhat([] { ParseMfaJson(Mfa(R"([0.5, 0.2, "hello"])"), "r.json"); }),
            "[gesture.timings.mfa] r.json: tiers.words.entries[0]: times must be finite seconds with 0 <= start <= end "
            "<= 86400, got [0.5,0.2,\"hello\"]");
  EXPECT_EQ(testing::ErrorId([] { ParseMfaJson(Mfa(R"([-0.1, 0.2, "hello"])"), "n.json"); }), "timings.mfa");
  const auto late_start =
      nlohmann::json::parse(R"({"start": 3, "end": 2, "tiers": {"words": {"entries": [[0, 1, "a"]]}}})");
  EXPECT_EQ(testing::ErrorWhat([&] { ParseMfaJson(late_start, "s.json"); }),
            "[gesture.timings.mfa] s.json: start: the recording starts (3 s) after it ends (2 s)");
  const auto bad_start = nlohmann::json::parse(R"({"start": -1, "tiers": {"words": {"entries": [[0, 1, "a"]]}}})");
  EXPECT_EQ(testing::ErrorWhat([&] { ParseMfaJson(bad_start, "s.json"); }),
            "[gesture.timings.mfa] s.json: start: expected the recording's start in seconds within [0, 86400], got -1");
}

TEST(MfaJsonTest, WordCountAndWordLengthAreLimited) {
  std::string entries;
  for (size_t i = 0; i <= kMaxWords; ++i)
    entries += (i == 0 ? "[" : ", [") + std::to_string(i) + ", " + std::to_string(i + 1) + ", \"w\"]";
  EXPECT_EQ(testing::ErrorId([&] { ParseMfaJson(Mfa(entries, "20000"), "m.json"); }), "timings.limit");
  EXPECT_EQ(testing::ErrorWhat([] {
              ParseMfaJson(Mfa("[0, 1, \"" + std::string(257, 'y') + "\"]"), "l.json");
            }).substr(0, 63),
            "[gesture.timings.limit] l.json: tiers.words.entries[0]: word 'y");
}

}  // namespace
}  // namespace gesture::speech
