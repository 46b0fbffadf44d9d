#include "text/sentences.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "core/error.h"

namespace gesture::text {
namespace {

std::vector<int> Counts(const std::vector<SentenceSpan>& spans) {
  std::vector<int> out;
  for (const auto& s : spans) out.push_back(s.word_count);
  return out;
}

// Every word belongs to exactly one chunk, in order, and no chunk exceeds the cap.
void ExpectCoversAllWords(const std::vector<SentenceSpan>& spans, size_t words, int max_words) {
  int next = 0;
  for (const auto& s : spans) {
    EXPECT_EQ(s.first_word, next);
    EXPECT_GE(s.word_count, 1);
    EXPECT_LE(s.word_count, max_words);
    next += s.word_count;
  }
  EXPECT_EQ(next, static_cast<int>(words));
}

TEST(SplitSentencesTest, SplitsAtTerminatorsFollowedBySpace) {
  const std::string text = "Hello there. How are you?! Fine; thanks";
  const auto words = SplitWords(text);
  const auto spans = SplitSentences(text, words);
  EXPECT_EQ(Counts(spans), (std::vector<int>{2, 3, 1, 1}));
  EXPECT_EQ(text.substr(spans[1].char_begin, spans[1].char_end - spans[1].char_begin), "How are you");
  EXPECT_EQ(spans[3].sentence_index, 3);
}

TEST(SplitSentencesTest, DecimalsAbbreviationsAndTitlesDoNotSplit) {
  const std::string text = "Mr. Smith paid 3.5 euros, e.g. cash. Dr. Who left\xE2\x80\xA6 then";
  const auto spans = SplitSentences(text, SplitWords(text));
  // "Mr." and "Dr." keep their sentences; "e.g. cash" has "g." + space: a sentence end by the rule
  EXPECT_EQ(Counts(spans), (std::vector<int>{8, 1, 3, 1}));
}

TEST(SplitSentencesTest, BlankLineEndsASentence) {
  const std::string text = "first part\n\nsecond part\nsame sentence";
  EXPECT_EQ(Counts(SplitSentences(text, SplitWords(text))), (std::vector<int>{2, 4}));
}

TEST(SplitSentencesTest, LongSentencesAreChunkedNearEquallyWithoutDroppingWords) {
  // appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "w" + std::to_string(i)
  auto append_words = [](std::string& text, int from, int to) {
    for (int i = from; i < to; ++i) {
      text += 'w';
      text += std::to_string(i);
      text += ' ';
    }
  };
  std::string text;
  append_words(text, 0, 41);
  auto words = SplitWords(text);
  auto spans = SplitSentences(text, words);
  EXPECT_EQ(Counts(spans), (std::vector<int>{21, 20}));
  EXPECT_EQ(spans[0].sentence_index, spans[1].sentence_index);
  append_words(text, 41, 100);
  words = SplitWords(text);
  spans = SplitSentences(text, words);
  EXPECT_EQ(Counts(spans), (std::vector<int>{34, 33, 33}));
  ExpectCoversAllWords(spans, words.size(), 40);
}

TEST(SplitSentencesTest, RandomTextsKeepEveryWord) {
  std::mt19937 rng(7);
  const char* separators[] = {" ", ", ", ". ", "! ", "? ", "; ", " -- ", "\n\n", "...", "."};
  for (int trial = 0; trial < 200; ++trial) {
    std::string text;
    const int n = static_cast<int>(rng() % 150);
    for (int i = 0; i < n; ++i) {
      text += "word";
      text += std::to_string(i);
      text += separators[rng() % 10];
    }
    const auto words = SplitWords(text);
    const int cap = 1 + static_cast<int>(rng() % 45);
    ExpectCoversAllWords(SplitSentences(text, words, {.max_words = cap}), words.size(), cap);
  }
}

TEST(SplitSentencesTest, EmptyTextAndBadCap) {
  EXPECT_TRUE(SplitSentences("", {}).empty());
  EXPECT_TRUE(SplitSentences(" ... ", SplitWords(" ... ")).empty());
  try {
    SplitSentences("a b", SplitWords("a b"), {.max_words = 0});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "text.sentence_params");
  }
}

std::vector<WordTiming> Timed(const std::vector<std::pair<double, double>>& intervals_ms) {
  std::vector<WordTiming> out;
  for (const auto& [start, end] : intervals_ms) out.push_back({.start_ms = start, .end_ms = end});
  return out;
}

TEST(SplitSentencesTest, PausesInTheTimingsEndSentencesToo) {
  // No punctuation (as in BEAT2's word tier): only the 250 ms gap after "went" ends a sentence; the 199 ms gap
  // after "we" does not.
  const std::string text = "we went home then we slept";
  const auto words = SplitWords(text);
  const auto timings = Timed({{0, 100}, {299, 400}, {650, 800}, {800, 900}, {900, 1000}, {1000, 1100}});
  const auto wait = Timed({{0, 100}, {299, 400}, {400, 800}, {800, 900}, {900, 1000}, {1000, 1100}});
  EXPECT_EQ(Counts(SplitSentences(text, words, {}, timings)), (std::vector<int>{2, 4}));
  EXPECT_EQ(Counts(SplitSentences(text, words, {}, wait)), (std::vector<int>{6}));
  EXPECT_EQ(Counts(SplitSentences(text, words, {.pause_ms = 0}, timings)), (std::vector<int>{6}));
  EXPECT_EQ(Counts(SplitSentences(text, words)), (std::vector<int>{6}));
  // punctuation and pauses both count
  const std::string punctuated = "we went. home then we slept";
  EXPECT_EQ(Counts(SplitSentences(punctuated, SplitWords(punctuated), {}, wait)), (std::vector<int>{2, 4}));
}

TEST(SplitSentencesTest, TimingsForTheWrongNumberOfWordsAreRefused) {
  try {
    SplitSentences("a b c", SplitWords("a b c"), {}, Timed({{0, 1}, {2, 3}}));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "text.sentence_timings");
  }
}

}  // namespace
}  // namespace gesture::text
