#include "speech/textgrid.h"

#include <gtest/gtest.h>

#include "support/error_id.h"

#include "core/error.h"
#include "core/file_util.h"

namespace gesture::speech {
namespace {

const std::string kBeat = std::string(GESTURE_TEST_DATA) + "/beat2/";
const std::string kData = std::string(GESTURE_TEST_DATA) + "/speech/";

struct BeatExpectation {
  std::string file;
  size_t words;  // non-empty intervals of the "words" tier, counted independently with a script
  std::string first_word;
  double first_start_ms, first_end_ms;
  std::string last_word;
  double last_start_ms, last_end_ms;
  double duration_ms;
};

TEST(TextGridTest, RealBeatSamplesGiveTheRightWordsAndTimes) {
  const std::vector<BeatExpectation> expected = {
      {"2_scott_0_1_1.TextGrid", 199, "the", 1420, 1520, "better", 61890, 62420, 64097.375},
      {"2_scott_0_2_2.TextGrid", 201, "so", 1450, 1870, "restaurants", 60100, 60810, 62000},
      {"2_scott_0_3_3.TextGrid", 187, "well", 1470, 2360, "others", 66700, 67190, 68000},
  };
  for (const auto& e : expected) {
    SCOPED_TRACE(e.file);
    const ImportedTimings t = ReadTextGrid(kBeat + e.file);
    ASSERT_EQ(t.words.size(), e.words);
    EXPECT_EQ(t.words.front().word, e.first_word);
    EXPECT_NEAR(t.words.front().start_ms, e.first_start_ms, 1e-6);
    EXPECT_NEAR(t.words.front().end_ms, e.first_end_ms, 1e-6);
    EXPECT_EQ(t.words.back().word, e.last_word);
    EXPECT_NEAR(t.words.back().start_ms, e.last_start_ms, 1e-6);
    EXPECT_NEAR(t.words.back().end_ms, e.last_end_ms, 1e-6);
    EXPECT_NEAR(t.duration_ms, e.duration_ms, 1e-6);
    for (size_t i = 1; i < t.words.size(); ++i) ASSERT_GE(t.words[i].start_ms, t.words[i - 1].end_ms - 1e-6);
    EXPECT_EQ(TextGridTierNames(ReadFile(kBeat + e.file), e.file), (std::vector<std::string>{"words", "phones"}));
  }
  // Contractions and digits come through as written ("i'm", "5").
  const ImportedTimings second = ReadTextGrid(kBeat + "2_scott_0_2_2.TextGrid");
  int digits = 0;
  for (const auto& w : second.words) digits += w.word == "5" ? 1 : 0;
  EXPECT_EQ(digits, 1);
  EXPECT_EQ(second.words.front().line, 20);  // line of the interval's xmin
}

void ExpectSmallFixture(const ImportedTimings& t) {
  ASSERT_EQ(t.words.size(), 4u);
  EXPECT_EQ(t.words[0].word, "Café");
  EXPECT_EQ(t.words[1].word, "naïve");
  EXPECT_EQ(t.words[2].word, "don't");
  EXPECT_EQ(t.words[3].word, "42");
  EXPECT_NEAR(t.words[1].start_ms, 710, 1e-9);
  EXPECT_NEAR(t.words[3].end_ms, 1900, 1e-9);
  EXPECT_NEAR(t.duration_ms, 2200, 1e-9);
}

TEST(TextGridTest, ShortFormAndEncodingsReadTheSame) {
  for (const char* name :
       {"short_form.TextGrid", "utf8_bom.TextGrid", "utf16le_bom.TextGrid", "utf16be_bom.TextGrid"}) {
    SCOPED_TRACE(name);
    ExpectSmallFixture(ReadTextGrid(kData + name));  // the "words" tier is the second one in these files
  }
}

TEST(TextGridTest, UsesFirstIntervalTierWhenNoneIsNamedWords) {
  const ImportedTimings t = ReadTextGrid(kData + "unnamed_tier.TextGrid");
  ASSERT_EQ(t.words.size(), 2u);
  EXPECT_EQ(t.words[1].word, "world");
  EXPECT_EQ(ReadTextGrid(kData + "short_form.TextGrid", {.tier_name = "phones"}).words.front().word, "K AE1 F EY1");
}

TEST(TextGridTest, SilenceMarkersAreDropped) {
  const std::string grid =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0\n3\n<exists>\n1\n\"IntervalTier\"\n\"words\"\n0\n3\n"
      "5\n0\n0.5\n\"sil\"\n0.5\n1\n\"say \"\"hi\"\"\"\n1\n1.5\n\"  \"\n1.5\n2\n\"<p:>\"\n2\n3\n\"#\"\n";
  const ImportedTimings t = ParseTextGrid(grid, "inline.TextGrid");
  ASSERT_EQ(t.words.size(), 1u);
  EXPECT_EQ(t.words[0].word, "say \"hi\"");  // "" is Praat's escaped quote
}

std::string ErrorOf(const std::string& bytes, const std::string& file, int* line) {
  try {
    ParseTextGrid(bytes, file);
  } catch (const Error& e) {
    *line = e.where().line;
    EXPECT_EQ(e.where().file, file);
    return e.id() + ": " + e.message();
  }
  return "no error";
}

TEST(TextGridTest, MalformedFilesNameFileAndLine) {
  int line = 0;
  try {
    ReadTextGrid(kData + "malformed_number.TextGrid");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "textgrid.syntax");
    EXPECT_EQ(e.where().line, 21);
    EXPECT_NE(std::string(e.what()).find("malformed_number.TextGrid:21"), std::string::npos);
    EXPECT_NE(e.message().find("1.0.0"), std::string::npos);
  }
  const std::string head =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0\n3\n<exists>\n1\n\"IntervalTier\"\n\"words\"\n0\n3\n";
  EXPECT_EQ(ErrorOf(head + "1\n0\n1\n\"unterminated\n", "a.TextGrid", &line).substr(0, 15), "textgrid.syntax");
  EXPECT_EQ(line, 14);  // where the string opens
  EXPECT_NE(ErrorOf(head + "2\n0\n1\n\"a\"\n", "b.TextGrid", &line).find("xmin of interval 2 of tier 1 (\"words\")"),
            std::string::npos);
  EXPECT_EQ(line, 15);  // the end of the file
  EXPECT_EQ(ErrorOf(head + "1\n2\n1\n\"a\"\n", "c.TextGrid", &line).substr(0, 17), "textgrid.interval");
  EXPECT_EQ(line, 12);
  EXPECT_NE(ErrorOf("File type = \"ooTextFile\"\nObject class = \"Pitch 1\"\n", "d.TextGrid", &line).find("Pitch 1"),
            std::string::npos);
  EXPECT_EQ(line, 2);
  EXPECT_EQ(
      ErrorOf(
          "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0\n1\n<exists>\n1\n\"TextTier\"\n\"p\"\n0\n1\n0\n",
          "e.TextGrid", &line)
          .substr(0, 13),
      "textgrid.tier");
  EXPECT_EQ(ErrorOf("ooBinaryFile\x08TextGrid", "f.TextGrid", &line).substr(0, 17), "textgrid.encoding");
}

// Found by tests/fuzz/textgrid_fuzz.cc: a count far outside any integer type was converted before it was range
// checked (undefined behaviour; the ASan + UBSan suite fails on it). Now every such count is a syntax error.
TEST(TextGridTest, HugeOrNonNumericCountsAreSyntaxErrors) {
  int line = 0;
  const std::string head = "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0\n3\n<exists>\n";
  for (const std::string count : {"2.22222e+34", "1e999", "-1e300", "3.5"}) {
    const std::string error = ErrorOf(head + count + "\n", "count.TextGrid", &line);
    EXPECT_EQ(error.substr(0, 15), "textgrid.syntax") << count << ": " << error;
    EXPECT_NE(error.find("expected a non-negative whole number for number of tiers (size), found " + count),
              std::string::npos)
        << error;
    EXPECT_EQ(line, 6) << count;
  }
}

TEST(TextGridTest, DetectsTextGridsByContent) {
  EXPECT_TRUE(LooksLikeTextGrid(ReadFile(kData + "utf16le_bom.TextGrid")));
  EXPECT_TRUE(LooksLikeTextGrid(ReadFile(kBeat + "2_scott_0_1_1.TextGrid")));
  EXPECT_FALSE(LooksLikeTextGrid("{\"words\": []}"));
}

// Issue 10: values that parse but are wrong are refused where they are parsed, with file, line and field.
std::string TwoWords(const std::string& xmax, const std::string& first_xmin, const std::string& last_xmax) {
  return "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = " + xmax +
         "\ntiers? <exists>\nsize = 1\nitem []:\n    item [1]:\n        class = \"IntervalTier\"\n"
         "        name = \"words\"\n        xmin = 0\n        xmax = " +
         xmax + "\n        intervals: size = 2\n        intervals [1]:\n            xmin = " + first_xmin +
         "\n            xmax = 0.5\n            text = \"hello\"\n        intervals [2]:\n"
         "            xmin = 0.5\n            xmax = " +
         last_xmax + "\n            text = \"world\"\n";
}

TEST(TextGridTest, NonFiniteNegativeOrHugeTimesAreRefusedWithLineAndField) {
  EXPECT_EQ(ParseTextGrid(TwoWords("1.2", "0", "1.0"), "ok.TextGrid").words.size(), 2u);
  EXPECT_EQ(testing::ErrorWhat([] { ParseTextGrid(TwoWords("1.2", "0", "1e999"), "inf.TextGrid"); }),
            "[gesture.textgrid.time] inf.TextGrid:21: item[1].intervals[2].xmax: xmax of interval 2 of tier 1 "
            "(\"words\") is 1e999 s; expected a time within [0, 86400] s");
  EXPECT_EQ(testing::ErrorWhat([] { ParseTextGrid(TwoWords("1.2", "-1e999", "1.0"), "ninf.TextGrid"); }),
            "[gesture.textgrid.time] ninf.TextGrid:16: item[1].intervals[1].xmin: xmin of interval 1 of tier 1 "
            "(\"words\") is -1e999 s; expected a time within [0, 86400] s");
  EXPECT_EQ(testing::ErrorWhat([] { ParseTextGrid(TwoWords("1.2", "-0.5", "1.0"), "neg.TextGrid"); }),
            "[gesture.textgrid.time] neg.TextGrid:16: item[1].intervals[1].xmin: xmin of interval 1 of tier 1 "
            "(\"words\") is -0.5 s; expected a time within [0, 86400] s");
  EXPECT_EQ(testing::ErrorWhat([] { ParseTextGrid(TwoWords("1e5", "0", "1.0"), "big.TextGrid"); }),
            "[gesture.textgrid.time] big.TextGrid:5: xmax: xmax of the TextGrid is 1e5 s; expected a time within "
            "[0, 86400] s");
}

// A 2-word TextGrid whose xmax claims 50000 s (within the 24 h limit) no longer sizes a silent track or a render
// from that claim: ResolveTimings refuses more than a minute of trailing silence (before anything is allocated).
TEST(TextGridTest, ClaimedDurationFarPastTheWordsIsRefused) {
  const ImportedTimings t = ParseTextGrid(TwoWords("50000", "0", "1.0"), "long.TextGrid");
  EXPECT_EQ(t.duration_field, "xmax");
  EXPECT_EQ(testing::ErrorWhat([&] { ResolveTimings(t); }),
            "[gesture.timings.duration] long.TextGrid: xmax: the file's duration (50000000 ms) runs 49999000 ms past "
            "its last word (ending at 1000 ms); at most 60000 ms of trailing silence are rendered");
  EXPECT_DOUBLE_EQ(ResolveTimings(ParseTextGrid(TwoWords("61", "0", "1.0"), "ok.TextGrid")).duration_ms, 61000.0);
}

// Old Mac OS line endings (CR only) are lines too, so errors name the right line.
TEST(TextGridTest, CarriageReturnOnlyLineEndsCountAsLines) {
  std::string cr = TwoWords("1.2", "-0.5", "1.0");
  for (char& c : cr) c = c == '\n' ? '\r' : c;
  EXPECT_EQ(testing::ErrorWhat([&] { ParseTextGrid(cr, "cr.TextGrid"); }).substr(0, 40),
            "[gesture.textgrid.time] cr.TextGrid:16: ");
  std::string good = TwoWords("1.2", "0", "1.0");
  for (char& c : good) c = c == '\n' ? '\r' : c;
  EXPECT_EQ(ParseTextGrid(good, "cr.TextGrid").words.at(1).line, 20);
}

// Issue 25. A long-form TextGrid with one "words" tier: grid and tier xmax, then (xmin, xmax, text) intervals.
struct Iv {
  std::string xmin, xmax, text;
};
std::string Grid(const std::string& xmax, const std::vector<Iv>& intervals, const std::string& tier_xmax = "") {
  std::string g = "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = " + xmax +
                  "\ntiers? <exists>\nsize = 1\nitem []:\n    item [1]:\n        class = \"IntervalTier\"\n"
                  "        name = \"words\"\n        xmin = 0\n        xmax = " +
                  (tier_xmax.empty() ? xmax : tier_xmax) +
                  "\n        intervals: size = " + std::to_string(intervals.size()) + "\n";
  for (size_t i = 0; i < intervals.size(); ++i) {
    g += "        intervals [" + std::to_string(i + 1) + "]:\n            xmin = " + intervals[i].xmin +
         "\n            xmax = " + intervals[i].xmax + "\n            text = \"" + intervals[i].text + "\"\n";
  }
  return g;
}
// Interval 2's text is on line 22, interval 1's xmin on line 16.
std::string HelloAnd(const std::string& second) { return Grid("1", {{"0", "0.5", "hello"}, {"0.5", "1", second}}); }

// Surrogates, overlongs, code points past U+10FFFF and truncated sequences (a Latin-1 'é' is one) used to pass (as
// UTF-8, or re-read as Latin-1) and failed later as `[json.exception.type_error.316]` when words.json was written.
TEST(TextGridTest, InvalidUtf8InALabelIsRefusedWithByteLineAndField) {
  const std::vector<std::pair<std::string, std::string>> cases = {{"\xED\xA0\x80", "a UTF-16 surrogate"},
                                                                  {"\xC0\xAF", "an overlong encoding"},
                                                                  {"\xE0\x80\xAF", "an overlong encoding"},
                                                                  {"\xF4\x90\x80\x80", "a code point above U+10FFFF"},
                                                                  {"\xC3", "a truncated sequence"},
                                                                  {"\xE9", "a truncated sequence"},
                                                                  {"\xFF", "byte 0xFF cannot start a sequence"},
                                                                  {"\xE2\x82", "a truncated sequence"}};
  for (const auto& [bad, reason] : cases) {
    const std::string grid = HelloAnd("wo" + bad + "rld");
    const size_t byte = grid.find("wo" + bad) + 2;
    EXPECT_EQ(testing::ErrorWhat([&] { ParseTextGrid(grid, "u.TextGrid"); }),
              "[gesture.textgrid.encoding] u.TextGrid:22: item[1].intervals[2].text: invalid UTF-8 at byte " +
                  std::to_string(byte) + " (" + reason +
                  "); a TextGrid must be UTF-8 or UTF-16 text (save it from Praat, or convert it with iconv)")
        << reason;
  }
  // The byte is the file's: a byte-order mark counts.
  const std::string bom = "\xEF\xBB\xBF" + HelloAnd("\xED\xA0\x80");
  EXPECT_NE(testing::ErrorWhat([&] { ParseTextGrid(bom, "b.TextGrid"); })
                .find("b.TextGrid:22: item[1].intervals[2].text: invalid UTF-8 at byte " +
                      std::to_string(bom.find("\xED\xA0\x80"))),
            std::string::npos);
  // Outside any string (a comment): refused with its line. Before a syntax error (the tier name's string is followed
  // by junk): the encoding is what is reported, so no message quotes the bytes.
  const std::string comment = HelloAnd("world") + "! note \xED\xA0\x80\n";
  EXPECT_EQ(testing::ErrorWhat([&] { ParseTextGrid(comment, "c.TextGrid"); })
                .rfind("[gesture.textgrid.encoding] c.TextGrid:23: invalid UTF-8 at byte " +
                           std::to_string(comment.find("\xED")) + " (a UTF-16 surrogate)",
                       0),
            0u);
  std::string tier_name = HelloAnd("world");
  tier_name.replace(tier_name.find("\"words\""), 7, "\"w\xC0\x80\" junk \"x\"");
  EXPECT_EQ(testing::ErrorId([&] { ParseTextGrid(tier_name, "n.TextGrid"); }), "textgrid.encoding");
  EXPECT_NE(testing::ErrorWhat([&] { ParseTextGrid(tier_name, "n.TextGrid"); }).find(":11: item[1].name: invalid"),
            std::string::npos);
  EXPECT_EQ(testing::ErrorId([&] { DecodeTextGridBytes(comment, "c.TextGrid"); }), "textgrid.encoding");
  // Valid non-ASCII text still reads.
  EXPECT_EQ(ParseTextGrid(HelloAnd("caf\xC3\xA9 \xF0\x9F\x98\x80"), "ok.TextGrid").words.at(1).word,
            "caf\xC3\xA9 \xF0\x9F\x98\x80");
}

TEST(TextGridTest, ATierWithoutWordsIsRefused) {
  const std::string none =
      "[gesture.timings.no_words] z.TextGrid: item[1].intervals: the file has no words (none, or only silences "
      "and empty labels); there is nothing to time gestures to";
  EXPECT_EQ(testing::ErrorWhat([] { ParseTextGrid(Grid("1", {}), "z.TextGrid"); }), none);
  EXPECT_EQ(testing::ErrorWhat([] {
              ParseTextGrid(Grid("1", {{"0", "0.3", ""}, {"0.3", "0.6", "sil"}, {"0.6", "1", " "}}), "z.TextGrid");
            }),
            none);
  EXPECT_EQ(testing::ErrorWhat([] { ParseTextGrid(Grid("1", {{"0", "1", "#"}}), "z.TextGrid"); }), none);
}

// xmax 1 s with words to 7.3 s gave a 1 s render with no gestures.
TEST(TextGridTest, AWordEndingAfterTheRecordingIsRefused) {
  EXPECT_EQ(testing::ErrorWhat([] {
              ParseTextGrid(Grid("1", {{"0", "0.5", "hello"}, {"0.5", "7.3", "world"}}), "end.TextGrid");
            }),
            "[gesture.timings.duration] end.TextGrid:20: item[1].intervals[2]: word 'world' ends at 7300 ms, after "
            "the recording's end (xmax = 1000 ms); every word must end within the recording (tolerance 1 ms)");
  // The tier's own end counts too.
  EXPECT_EQ(testing::ErrorWhat([] {
              ParseTextGrid(Grid("8", {{"0", "0.5", "hello"}, {"0.5", "7.3", "world"}}, "2"), "tier.TextGrid");
            }),
            "[gesture.timings.duration] tier.TextGrid:20: item[1].intervals[2]: word 'world' ends at 7300 ms, after "
            "the recording's end (item[1].xmax = 2000 ms); every word must end within the recording (tolerance 1 ms)");
  // Within the 1 ms tolerance: read as it is.
  EXPECT_DOUBLE_EQ(
      ParseTextGrid(Grid("1", {{"0", "0.5", "hello"}, {"0.5", "1.0009", "world"}}), "ok.TextGrid").words[1].end_ms,
      1000.9);
}

TEST(TextGridTest, OverlappingWordsAreRefused) {
  EXPECT_EQ(testing::ErrorWhat([] {
              ParseTextGrid(Grid("2", {{"0", "0.5", "hello"}, {"0.4", "1", "world"}}), "o.TextGrid");
            }),
            "[gesture.timings.overlap] o.TextGrid:20: item[1].intervals[2]: word 'world' starts at 400 ms, before "
            "the previous word 'hello' (item[1].intervals[1]) ends at 500 ms; words must not overlap (tolerance 1 "
            "ms)");
  // A silence between them does not hide it; 1 ms of rounding is accepted.
  EXPECT_EQ(
      testing::ErrorId([] {
        ParseTextGrid(Grid("2", {{"0", "0.5", "hello"}, {"0.3", "0.3", ""}, {"0.3", "1", "world"}}), "o.TextGrid");
      }),
      "timings.overlap");
  EXPECT_EQ(ParseTextGrid(Grid("2", {{"0", "0.5", "hello"}, {"0.4995", "1", "world"}}), "ok.TextGrid").words.size(),
            2u);
}

TEST(TextGridTest, WordCountLabelLengthAndFileSizeAreLimited) {
  std::vector<Iv> many;
  for (size_t i = 0; i <= kMaxWords; ++i) many.push_back({std::to_string(i * 0.1), std::to_string((i + 1) * 0.1), "w"});
  EXPECT_EQ(testing::ErrorWhat([&] { ParseTextGrid(Grid("1001", many), "many.TextGrid"); }),
            "[gesture.timings.limit] many.TextGrid: item[1].intervals: the file has 10001 words; at most 10000 words "
            "are read from one timings file (split the recording into several)");
  many.pop_back();
  EXPECT_EQ(ParseTextGrid(Grid("1001", many), "ok.TextGrid").words.size(), kMaxWords);
  EXPECT_EQ(testing::ErrorWhat([] { ParseTextGrid(HelloAnd(std::string(257, 'a')), "long.TextGrid"); }),
            "[gesture.timings.limit] long.TextGrid:20: item[1].intervals[2]: word '" + std::string(40, 'a') +
                "...' is 257 bytes long; at most 256 bytes per word are read");
  EXPECT_EQ(ParseTextGrid(HelloAnd(std::string(256, 'a')), "ok.TextGrid").words.size(), 2u);
  EXPECT_EQ(testing::ErrorId([] { ParseTextGrid(std::string(kMaxTimingsFileBytes + 1, ' '), "huge.TextGrid"); }),
            "timings.limit");
}

}  // namespace
}  // namespace gesture::speech
