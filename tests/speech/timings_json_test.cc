#include "speech/timings_json.h"

#include <gtest/gtest.h>

#include <chrono>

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

// Issue 25: every reader validates UTF-8 itself and names the byte, line, column and field (the parser said only
// "ill-formed UTF-8 byte"; a TextGrid's surrogates reached the JSON writer as `[json.exception.type_error.316]`).
TEST(TimingsJsonTest, InvalidUtf8IsRefusedWithByteLineColumnAndField) {
  using testing::ErrorWhat;
  const std::string gesture =
      "{\"words\": [\n {\"word\": \"a\", \"start_ms\": 0, \"end_ms\": 5},\n {\"word\": \"wo\xED\xA0\x80\"}]}";
  EXPECT_EQ(ErrorWhat([&] { ParseTimingsJson(gesture, "t.json"); }),
            "[gesture.timings.json] t.json:3:14: words[1].word: invalid UTF-8 at byte " +
                std::to_string(gesture.find('\xED')) + " (a UTF-16 surrogate); a JSON file must be UTF-8 text");
  const std::string whisper = "[{\"text\": \"ok\", \"start\": 0, \"end\": 0.5}, {\"text\": \"caf\xE9\", \"start\": 1}]";
  EXPECT_EQ(ErrorWhat([&] { ParseTimingsJson(whisper, "w.json"); }),
            "[gesture.timings.json] w.json:1:55: [1].text: invalid UTF-8 at byte 54 (a truncated sequence); a JSON "
            "file must be UTF-8 text");
  const std::string azure = "{\"text\": \"\xC0\xAF\", \"words\": [{\"Word\": \"hi\", \"Offset\": 0, \"Duration\": 5}]}";
  EXPECT_EQ(ErrorWhat([&] { ParseTimingsJson(azure, "a.json"); }),
            "[gesture.timings.json] a.json:1:11: text: invalid UTF-8 at byte 10 (an overlong encoding); a JSON file "
            "must be UTF-8 text");
}

TEST(TimingsJsonTest, NoWordsAreRefusedInEveryVariant) {
  using testing::ErrorWhat;
  EXPECT_EQ(ErrorWhat([] { ParseTimingsJson("{\"words\": []}", "e.json"); }),
            "[gesture.timings.no_words] e.json: words: the file has no words (none, or only silences and empty "
            "labels); there is nothing to time gestures to");
  EXPECT_EQ(ErrorWhat([] { ParseTimingsJson("[]", "e.json"); }).substr(0, 46),
            "[gesture.timings.no_words] e.json: words: the ");
  EXPECT_EQ(ErrorWhat([] {
              ParseTimingsJson(R"([{"word": ",", "start": 0, "end": 0.1}, {"word": "", "start": 0.1,
                                               "end": 0.2}])",
                               "p.json");
            }),
            "[gesture.timings.no_words] p.json: words: the file has no words (its labels have no letters or digits); "
            "there is nothing to time gestures to");
}

TEST(TimingsJsonTest, AWordEndingAfterTheDeclaredDurationIsRefused) {
  EXPECT_EQ(testing::ErrorWhat([] {
              ParseTimingsJson(
                  "{\"duration_ms\": 1000, \"words\": [\n{\"word\": \"a\", \"start_ms\": 0, \"end_ms\": 500},\n"
                  "{\"word\": \"late\", \"start_ms\": 500, \"end_ms\": 7300}]}",
                  "d.json");
            }),
            "[gesture.timings.duration] d.json:3: words[1]: word 'late' ends at 7300 ms, after the recording's end "
            "(duration_ms = 1000 ms); every word must end within the recording (tolerance 1 ms)");
  EXPECT_EQ(ParseTimingsJson(
                "{\"duration_ms\": 1000, \"words\": [{\"word\": \"a\", \"start_ms\": 0, \"end_ms\": 1001}]}", "ok.json")
                .words.size(),
            1u);
}

TEST(TimingsJsonTest, OverlappingWordsAreRefusedInEveryVariant) {
  using testing::ErrorId;
  EXPECT_EQ(testing::ErrorWhat([] {
              ParseTimingsJson(
                  "[{\"word\": \"a\", \"start_ms\": 0, \"end_ms\": 500},\n"
                  "{\"word\": \"b\", \"start_ms\": 300, \"end_ms\": 900}]",
                  "o.json");
            }),
            "[gesture.timings.overlap] o.json:2: words[1]: word 'b' starts at 300 ms, before the previous word 'a' "
            "(words[0]) ends at 500 ms; words must not overlap (tolerance 1 ms)");
  EXPECT_EQ(ErrorId([] {
              ParseTimingsJson(R"([{"word": "a", "start": 0, "end": 0.5}, {"word": "b", "start": 0.4, "end": 1}])",
                               "w");
            }),
            "timings.overlap");
  EXPECT_EQ(ErrorId([] {
              ParseTimingsJson(R"([{"Word": "a", "Offset": 0, "Duration": 5000000},
                                   {"Word": "b", "Offset": 4000000, "Duration": 5000000}])",
                               "az");
            }),
            "timings.overlap");
  EXPECT_EQ(ParseTimingsJson(R"([{"word": "a", "start_ms": 0, "end_ms": 500.9}, {"word": "b", "start_ms": 500,
                                 "end_ms": 900}])",
                             "ok")
                .words.size(),
            2u);
}

// Negative, non-finite and reversed times, in each variant.
TEST(TimingsJsonTest, NegativeNanAndReversedTimesAreRefusedInEveryVariant) {
  using testing::ErrorWhat;
  EXPECT_EQ(ErrorWhat([] { ParseTimingsJson(R"([{"word": "a", "start": 0.5, "end": 0.2}])", "w.json"); }),
            "[gesture.timings.json] w.json:1: words[0].end_ms: word ends (200.000000 ms) before it starts (500.000000 "
            "ms)");
  EXPECT_EQ(ErrorWhat([] { ParseTimingsJson(R"([{"word": "a", "start": -0.5, "end": 0.2}])", "w.json"); }),
            "[gesture.timings.json] w.json:1: words[0].start_ms: start -500 ms is outside [0, 86400000] ms (24 h)");
  EXPECT_EQ(ErrorWhat([] { ParseTimingsJson(R"([{"word": "a", "offset": "PTnanS", "duration": "PT1S"}])", "i.json"); }),
            "[gesture.timings.json] i.json:1: words[0].start_ms: start nan ms is outside [0, 86400000] ms (24 h)");
  EXPECT_EQ(
      testing::ErrorId([] { ParseTimingsJson(R"([{"word": "a", "offsetInTicks": 10, "durationInTicks": -5}])", "t"); }),
      "timings.json");
}

TEST(TimingsJsonTest, WordCountAndWordLengthAreLimited) {
  std::string many = "[";
  for (size_t i = 0; i <= kMaxWords; ++i)
    many += (i == 0 ? "" : ",") + std::string("{\"word\": \"w\", \"start_ms\": ") + std::to_string(i) +
            ", \"end_ms\": " + std::to_string(i + 1) + "}";
  EXPECT_EQ(testing::ErrorWhat([&] { ParseTimingsJson(many + "]", "many.json"); }),
            "[gesture.timings.limit] many.json: words: the file has 10001 words; at most 10000 words are read from one "
            "timings file (split the recording into several)");
  const std::string long_word = "[{\"word\": \"" + std::string(300, 'x') + "\", \"start_ms\": 0, \"end_ms\": 1}]";
  EXPECT_EQ(testing::ErrorWhat([&] { ParseTimingsJson(long_word, "long.json"); }),
            "[gesture.timings.limit] long.json:1: words[0]: word '" + std::string(40, 'x') +
                "...' is 300 bytes long; at most 256 bytes per word are read");
}

// The line of each word was counted from the start of the file for every word (20,000 words: 3 s, 200,000: over
// two minutes). 10,000 words with 4 KB of padding each (40 MB): one pass reads it in well under a second; counting
// from the start for every word scans 200 GB.
TEST(TimingsJsonTest, ReadingCostIsLinearInTheFileSize) {
  const std::string padding(4000, ' ');
  std::string json = "{\"words\": [\n";
  for (size_t i = 0; i < kMaxWords; ++i)
    json += (i == 0 ? "" : ",\n") + padding + "{\"word\": \"hello\", \"start_ms\": " + std::to_string(i * 10) +
            ", \"end_ms\": " + std::to_string(i * 10 + 5) + "}";
  json += "\n]}\n";
  const auto start = std::chrono::steady_clock::now();
  const ImportedTimings t = ParseTimingsJson(json, "padded.json");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(t.words.size(), kMaxWords);
  EXPECT_EQ(t.words.back().line, static_cast<int>(kMaxWords) + 1);
  EXPECT_LT(seconds, 5.0);
}

}  // namespace
}  // namespace gesture::speech
