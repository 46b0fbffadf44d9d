#include "speech/timings_json.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include "support/error_id.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/file_util.h"
#include "speech/timings.h"

namespace gesture::speech {
namespace {

const std::string kData = std::string(GESTURE_TEST_DATA) + "/speech/";

TEST(TimingsJsonTest, RoundTripKeepsTextWordsAndTimes) {
  TimingsDocument doc;
  doc.text = "Well, café 42!";
  doc.words = {{"Well", 0, 4, 0.0, 251.25}, {"café", 6, 11, 300.5, 612.125}, {"42", 12, 14, 700.0, 1400.75}};
  doc.duration_ms = 1600.0;
  doc.source = "unit test";
  const std::string path =
      (std::filesystem::temp_directory_path() / ("gesture_timings_" + std::to_string(::getpid()) + ".json")).string();
  WriteTimingsJson(path, doc);
  const ImportedTimings imported = ReadTimingsJson(path);
  std::remove(path.c_str());
  EXPECT_EQ(imported.text, doc.text);
  EXPECT_DOUBLE_EQ(imported.duration_ms, 1600.0);
  const TimedText t = ResolveTimings(imported);
  ASSERT_EQ(t.words.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(t.words[i].text, doc.words[i].text);
    EXPECT_EQ(t.words[i].char_begin, doc.words[i].char_begin);
    EXPECT_EQ(t.words[i].char_end, doc.words[i].char_end);
    EXPECT_DOUBLE_EQ(t.words[i].start_ms, doc.words[i].start_ms);
    EXPECT_DOUBLE_EQ(t.words[i].end_ms, doc.words[i].end_ms);
    EXPECT_EQ(imported.words[i].line, 8 + static_cast<int>(i));  // one word per line after the header
  }
  // Encoding is deterministic, and the header fields come first in documented order.
  const std::string json = EncodeTimingsJson(doc);
  EXPECT_EQ(json, EncodeTimingsJson(doc));
  EXPECT_EQ(json.rfind("{\n  \"format\": \"gesture.timings\",\n  \"version\": 1,\n  \"text\"", 0), 0u);
}

TEST(TimingsJsonTest, AcceptsSecondsTicksAndIsoDurations) {
  const ImportedTimings whisper = ReadTimingsJson(kData + "whisper_style.json");
  ASSERT_EQ(whisper.words.size(), 3u);
  EXPECT_DOUBLE_EQ(whisper.words[1].start_ms, 420.0);
  EXPECT_DOUBLE_EQ(whisper.words[1].end_ms, 910.0);
  const ImportedTimings azure = ParseTimingsJson(
      R"([{"Word": "hi", "Offset": 5000000, "Duration": 2500000},
          {"word": "there", "offset": "PT0.8S", "duration": "PT0.35S"},
          {"word": "you", "offsetInTicks": 12000000, "durationInTicks": 1000000}])",
      "azure.json");
  ASSERT_EQ(azure.words.size(), 3u);
  EXPECT_DOUBLE_EQ(azure.words[0].start_ms, 500.0);
  EXPECT_DOUBLE_EQ(azure.words[0].end_ms, 750.0);
  EXPECT_DOUBLE_EQ(azure.words[1].start_ms, 800.0);
  EXPECT_NEAR(azure.words[1].end_ms, 1150.0, 1e-9);
  EXPECT_DOUBLE_EQ(azure.words[2].end_ms, 1300.0);
  EXPECT_EQ(azure.words[2].line, 3);
}

Error ParseError(const std::string& json) {
  try {
    ParseTimingsJson(json, "bad.json");
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << json;
  return Error("none", "");
}

TEST(TimingsJsonTest, ErrorsNameFileLineAndField) {
  Error syntax = ParseError("{\n  \"words\": [\n    {\"word\": \"a\",, }\n  ]\n}\n");
  EXPECT_EQ(syntax.id(), "timings.json");
  EXPECT_EQ(syntax.where().file, "bad.json");
  EXPECT_EQ(syntax.where().line, 3);

  Error missing = ParseError(
      "{\"words\": [\n {\"word\": \"a\", \"start_ms\": 0, \"end_ms\": 5},\n {\"word\": \"b\", \"start_ms\": 9}\n]}");
  EXPECT_EQ(missing.where().line, 3);
  EXPECT_EQ(missing.where().field, "words[1].end_ms");
  EXPECT_NE(std::string(missing.what()).find("bad.json:3: words[1].end_ms"), std::string::npos);

  Error type = ParseError("[\n{\"word\": 7, \"start_ms\": 0, \"end_ms\": 5}]");
  EXPECT_EQ(type.where().field, "words[0].word");
  EXPECT_EQ(type.where().line, 2);

  Error order = ParseError("[{\"word\": \"a\", \"start_ms\": 10, \"end_ms\": 5}]");
  EXPECT_NE(order.message().find("before it starts"), std::string::npos);
  Error time_order = ParseError(
      "[{\"word\": \"a\", \"start_ms\": 10, \"end_ms\": 15},\n{\"word\": \"b\", \"start_ms\": 5, \"end_ms\": 6}]");
  EXPECT_EQ(time_order.where().line, 2);
  EXPECT_EQ(ParseError("{\"format\": \"other\", \"words\": []}").where().field, "format");
  EXPECT_EQ(ParseError("{\"text\": \"x\"}").where().field, "words");
  // Strings containing brackets and escaped quotes do not confuse the line finder.
  Error tricky = ParseError(
      "{\"text\": \"[a, \\\"b\\\"]\", \"words\": [\n{\"word\": \"x]\", \"start_ms\": 0, \"end_ms\": 1},\n{\"word\": "
      "\"y\"}]}");
  EXPECT_EQ(tricky.where().line, 3);
}

// Issue 10: library exception text never reaches the user; times are finite and within 24 h.
TEST(TimingsJsonTest, OverflowingAndOutOfRangeNumbersNameTheField) {
  using testing::ErrorWhat;
  EXPECT_EQ(ErrorWhat([] {
              ParseTimingsJson("{\"words\": [\n {\"word\": \"a\", \"start_ms\": 1e999, \"end_ms\": 5}]}", "t.json");
            }),
            "[gesture.timings.json] t.json:2:28: number 1e999 is out of range (it does not fit a double)");
  EXPECT_EQ(ErrorWhat([] { ParseTimingsJson("[\n {\"word\": \"a\", \"start_ms\": -5, \"end_ms\": 5}]", "t.json"); }),
            "[gesture.timings.json] t.json:2: words[0].start_ms: start -5 ms is outside [0, 86400000] ms (24 h)");
  EXPECT_EQ(ErrorWhat([] { ParseTimingsJson("[\n {\"word\": \"a\", \"start\": 0, \"end\": 1e300}]", "t.json"); }),
            "[gesture.timings.json] t.json:2: words[0].end_ms: end 1e+303 ms is outside [0, 86400000] ms (24 h)");
  EXPECT_EQ(ErrorWhat([] { ParseTimingsJson("{\"duration_ms\": 1e300, \"words\": []}", "t.json"); }),
            "[gesture.timings.json] t.json: duration_ms: expected a number in [0, 86400000] (ms, 24 h), got 1e+300");
  EXPECT_EQ(ErrorWhat([] { ParseTimingsJson("{\"duration_ms\": \"long\", \"words\": []}", "t.json"); }),
            "[gesture.timings.json] t.json: duration_ms: expected a number in [0, 86400000] (ms, 24 h), got \"long\"");
}

}  // namespace
}  // namespace gesture::speech
