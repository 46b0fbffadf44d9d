#include "speech/timings.h"

#include <gtest/gtest.h>

#include "support/error_id.h"

#include "core/error.h"
#include "core/file_util.h"
#include "speech/timings_json.h"
#include "text/words.h"

namespace gesture::speech {
namespace {

const std::string kBeat = std::string(GESTURE_TEST_DATA) + "/beat2/";
const std::string kData = std::string(GESTURE_TEST_DATA) + "/speech/";

ImportedTimings Imported(std::vector<TimedWord> words) {
  ImportedTimings t;
  t.file = "take.json";
  t.words = std::move(words);
  return t;
}

TEST(TimingsTest, MapsOntoTextIgnoringCaseAndPunctuation) {
  const auto imported =
      Imported({{"so", 0, 100, 3}, {"i'm", 100, 250, 4}, {"dont", 250, 400, 5}, {"well-known", 400, 600, 6}});
  const TimedText t = ResolveTimings(imported, "So, I\xE2\x80\x99m... don't: well-known!");
  ASSERT_EQ(t.words.size(), 4u);
  EXPECT_EQ(t.words[1].text, "I\xE2\x80\x99m");
  EXPECT_EQ(t.words[1].char_begin, 4);
  EXPECT_DOUBLE_EQ(t.words[1].start_ms, 100);
  EXPECT_DOUBLE_EQ(t.words[3].end_ms, 600);
  EXPECT_DOUBLE_EQ(t.duration_ms, 600);  // no duration in the file: the last word's end
}

TEST(TimingsTest, WithoutTextTheWordsAreJoined) {
  const TimedText t = ResolveTimings(Imported({{"hello", 0, 100, 1}, {"world", 150, 300, 2}}));
  EXPECT_EQ(t.text, "hello world");
  ASSERT_EQ(t.words.size(), 2u);
  EXPECT_EQ(t.words[1].char_begin, 6);
}

TEST(TimingsTest, ImportedWordWithSeveralTextWordsIsShared) {
  // "3.5" is one imported word but two text words: its 300 ms are split by length (1:1).
  const TimedText t = ResolveTimings(Imported({{"3.5", 0, 300, 1}, {"km", 300, 500, 2}}), "3.5 km");
  ASSERT_EQ(t.words.size(), 3u);
  EXPECT_DOUBLE_EQ(t.words[1].start_ms, 150);
  EXPECT_DOUBLE_EQ(t.words[0].end_ms, 150);
}

TEST(TimingsTest, MismatchNamesTheFirstDifferingWord) {
  const auto imported = Imported({{"the", 0, 1, 7}, {"cat", 1, 2, 11}, {"sat", 2, 3, 15}});
  try {
    ResolveTimings(imported, "The dog sat");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "timings.mismatch");
    EXPECT_EQ(e.where().file, "take.json");
    EXPECT_EQ(e.where().line, 11);
    EXPECT_NE(e.message().find("word 1 of the timings is 'cat' but word 1 of the text is 'dog'"), std::string::npos);
  }
  try {
    ResolveTimings(imported, "The cat sat down");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("the timings have 3 words but the text has 4"), std::string::npos);
    EXPECT_NE(e.message().find("word 3 'down'"), std::string::npos);
  }
}

TEST(TimingsTest, BeatTextGridMapsOntoItsOwnScriptWords) {
  // The BEAT tier has no punctuation; mapping onto its own words joined gives one timing per word.
  const ImportedTimings imported = ReadTimingsFile(kBeat + "2_scott_0_1_1.TextGrid");
  const TimedText t = ResolveTimings(imported);
  ASSERT_EQ(t.words.size(), 199u);
  EXPECT_EQ(text::SplitWords(t.text).size(), 199u);
  EXPECT_NEAR(t.duration_ms, 64097.375, 1e-6);
  // The same words with punctuation and capitals map too.
  std::string script;
  for (size_t i = 0; i < imported.words.size(); ++i) {
    std::string w = imported.words[i].word;
    if (i == 0) w[0] = static_cast<char>(w[0] - 'a' + 'A');
    script += w + (i % 10 == 9 ? ". " : " ");
  }
  EXPECT_EQ(ResolveTimings(imported, script).words.size(), 199u);
}

TEST(TimingsTest, DetectsFormatByContent) {
  EXPECT_EQ(ReadTimingsFile(kData + "utf16be_bom.TextGrid").words.size(), 4u);
  EXPECT_EQ(ReadTimingsFile(kData + "whisper_style.json").words.size(), 3u);
  try {
    ReadTimingsFile(kData + "README.md");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "timings.format");
  }
}

// A word with no duration fails at import, naming the file and line (not late, in playback, naming no file).
TEST(TimingsTest, WordsWithoutDurationFailEarlyNamingTheFile) {
  ImportedTimings t = Imported({{.word = "hello", .start_ms = 0, .end_ms = 400, .line = 2},
                                {.word = "world", .start_ms = 500, .end_ms = 500, .line = 3}});
  EXPECT_EQ(testing::ErrorWhat([&] { ResolveTimings(t); }),
            "[gesture.timings.word_duration] take.json:3: word 'world' has no duration (it starts and ends at 500 ms); "
            "every word needs end > start");
  t.words[1].word = "...";  // no word characters: dropped, so its interval does not matter
  EXPECT_EQ(ResolveTimings(t).words.size(), 1u);
}

TEST(TimingsTest, DurationMayRunAMinutePastTheLastWordAtMost) {
  ImportedTimings t = Imported({{.word = "hello", .start_ms = 0, .end_ms = 400, .line = 2}});
  t.duration_ms = 60400;
  t.duration_field = "duration_ms";
  EXPECT_DOUBLE_EQ(ResolveTimings(t).duration_ms, 60400);
  t.duration_ms = 60401;
  EXPECT_EQ(testing::ErrorWhat([&] { ResolveTimings(t); }),
            "[gesture.timings.duration] take.json: duration_ms: the file's duration (60401 ms) runs 60001 ms past its "
            "last word (ending at 400 ms); at most 60000 ms of trailing silence are rendered");
}

// Issue 25: a timings file larger than kMaxTimingsFileBytes is refused before it is parsed.
TEST(TimingsTest, FilesOverTheSizeLimitAreRefused) {
  std::string huge(kMaxTimingsFileBytes + 1, ' ');
  huge[0] = '{';
  EXPECT_EQ(testing::ErrorWhat([&] { ParseTimingsFile(huge, "huge.json"); }),
            "[gesture.timings.limit] huge.json: the file is 67108865 bytes; timings files of at most 67108864 bytes "
            "(64 MiB) are read");
  EXPECT_EQ(testing::ErrorId([&] { ParseTimingsJson(huge, "huge.json"); }), "timings.limit");
}

// The checks every reader shares, on words built in memory.
TEST(TimingsTest, SharedChecksNameTheWordsFieldAndTimes) {
  ImportedTimings t = Imported({{.word = "hello", .start_ms = 0, .end_ms = 400, .line = 2, .field = "words[0]"},
                                {.word = "world", .start_ms = 500, .end_ms = 900, .line = 3, .field = "words[1]"}});
  CheckImportedTimings(t);
  t.duration_ms = 899;
  t.duration_field = "duration_ms";
  CheckImportedTimings(t);  // within the 1 ms tolerance
  t.duration_ms = 898.5;
  EXPECT_EQ(testing::ErrorWhat([&] { CheckImportedTimings(t); }),
            "[gesture.timings.duration] take.json:3: words[1]: word 'world' ends at 900 ms, after the recording's end "
            "(duration_ms = 898.5 ms); every word must end within the recording (tolerance 1 ms)");
  t.duration_field.clear();
  t.words[1].start_ms = 398.5;
  EXPECT_EQ(testing::ErrorId([&] { CheckImportedTimings(t); }), "timings.overlap");
  t.words[1].start_ms = 399.5;
  CheckImportedTimings(t);
}

}  // namespace
}  // namespace gesture::speech
