#include "speech/word_alignment.h"

#include <gtest/gtest.h>

namespace gesture::speech {
namespace {

// At 1000 Hz one sample is one millisecond, which keeps expected times readable.
constexpr int kRate = 1000;

std::vector<int16_t> Voiced(size_t n) { return std::vector<int16_t>(n, 1000); }

std::vector<double> Starts(const std::vector<WordTiming>& words) {
  std::vector<double> out;
  for (const auto& w : words) out.push_back(w.start_ms);
  return out;
}

TEST(WordAlignmentTest, NumberWithSeveralEventsIsOneWord) {
  // "42" is spoken "forty two": two events inside the word.
  const auto words = AlignWordEvents(
      "I have 42 apples", {{1, 1, 0}, {3, 4, 1000}, {8, 2, 2000}, {9, 2, 3000}, {11, 6, 4000}}, Voiced(5000), kRate);
  ASSERT_EQ(words.size(), 4u);
  EXPECT_EQ(Starts(words), (std::vector<double>{0, 1000, 2000, 4000}));
  EXPECT_EQ(words[2].text, "42");
  EXPECT_EQ(words[2].char_begin, 7);
  EXPECT_EQ(words[2].char_end, 9);
  EXPECT_DOUBLE_EQ(words[2].end_ms, 4000);  // no pause: ends where the next word starts
  EXPECT_DOUBLE_EQ(words[3].end_ms, 5000);  // last word: end of the voiced audio
}

TEST(WordAlignmentTest, SurplusEventsGoToFollowingEventlessWords) {
  // espeak-ng reports "3.5" as three(pos 1) point(pos 2 = '.') five(pos 2 again).
  const auto words = AlignWordEvents("3.5 ok", {{1, 3, 0}, {2, 3, 100}, {2, 3, 200}, {5, 2, 300}}, Voiced(400), kRate);
  ASSERT_EQ(words.size(), 3u);
  EXPECT_EQ(Starts(words), (std::vector<double>{0, 200, 300}));
}

TEST(WordAlignmentTest, EventOnPrefixSymbolGoesToNextWord) {
  // "$5": the event sits on '$', after a space, so it belongs to "5", not to "paid".
  const auto words = AlignWordEvents("paid $5", {{1, 4, 0}, {6, 1, 100}}, Voiced(300), kRate);
  EXPECT_EQ(Starts(words), (std::vector<double>{0, 100}));
}

TEST(WordAlignmentTest, WordsWithoutEventsAreInterpolatedByLength) {
  // "e.g." has one event for two text words; "e" and "g" share [0, 300) by code-point length (1:1).
  const auto words = AlignWordEvents("e.g. well", {{1, 1, 0}, {6, 4, 300}}, Voiced(600), kRate);
  ASSERT_EQ(words.size(), 3u);
  EXPECT_EQ(Starts(words), (std::vector<double>{0, 150, 300}));
  // Trailing words without events share the span up to the end of the voiced audio.
  const auto tail = AlignWordEvents("one two six", {{1, 3, 0}}, Voiced(900), kRate);
  EXPECT_EQ(Starts(tail), (std::vector<double>{0, 300, 600}));
  // No events at all: the voiced span is shared.
  const auto none = AlignWordEvents("ab cd", {}, Voiced(400), kRate);
  EXPECT_EQ(Starts(none), (std::vector<double>{0, 200}));
}

TEST(WordAlignmentTest, PositionsAreCodePointsNotBytes) {
  // "日本語" is 3 code points but 9 bytes; espeak-ng puts "test" at code point 5 (1-based).
  const auto words = AlignWordEvents("日本語 test", {{1, 3, 0}, {5, 4, 500}}, Voiced(800), kRate);
  ASSERT_EQ(words.size(), 2u);
  EXPECT_EQ(words[1].text, "test");
  EXPECT_EQ(words[1].char_begin, 10);
  EXPECT_DOUBLE_EQ(words[1].start_ms, 500);
  EXPECT_EQ(CodePointByteOffsets("aé日"), (std::vector<size_t>{0, 1, 3, 6}));
}

TEST(WordAlignmentTest, PauseAfterAWordIsNotPartOfIt) {
  std::vector<int16_t> audio = Voiced(1000);
  for (int i = 400; i < 590; ++i) audio[static_cast<size_t>(i)] = 0;  // pause; "world" sounds 10 ms before its event
  const auto words = AlignWordEvents("Hello, world", {{1, 5, 0}, {8, 5, 600}}, audio, kRate);
  EXPECT_DOUBLE_EQ(words[0].end_ms, 400);
  EXPECT_DOUBLE_EQ(words[1].end_ms, 1000);
  // A short closure (20 ms < 30 ms) is not a pause.
  std::vector<int16_t> closure = Voiced(1000);
  for (int i = 560; i < 580; ++i) closure[static_cast<size_t>(i)] = 0;
  EXPECT_DOUBLE_EQ(AlignWordEvents("Hello, world", {{1, 5, 0}, {8, 5, 600}}, closure, kRate)[0].end_ms, 600);
}

TEST(WordAlignmentTest, OrderIsMonotoneAndEveryWordHasPositiveDuration) {
  // A zero-length event and an event pointing backwards must not reorder words; a tie moves 1 ms later.
  const auto words = AlignWordEvents(
      "a b c d", {{1, 1, 0}, {3, 1, 100}, {1, 0, 150}, {1, 1, 200}, {5, 1, 200}, {7, 1, 300}}, Voiced(400), kRate);
  ASSERT_EQ(words.size(), 4u);
  for (size_t i = 0; i < words.size(); ++i) {
    EXPECT_LT(words[i].start_ms, words[i].end_ms) << i;
    if (i > 0) {
      EXPECT_LT(words[i - 1].start_ms, words[i].start_ms) << i;
    }
  }
  EXPECT_DOUBLE_EQ(words[2].start_ms, 200);
  EXPECT_DOUBLE_EQ(words[3].start_ms, 300);
  const auto tie = AlignWordEvents("x y", {{1, 1, 0}, {3, 1, 0}}, Voiced(100), kRate);
  EXPECT_EQ(Starts(tie), (std::vector<double>{0, 1}));
}

TEST(WordAlignmentTest, EventWordsAreTheOnesTheTimingsUse) {
  // "3.5 ok": rule 2 hands "five" (reported at '.') to "5"; the zero-length event is ignored (-1) by the
  // timings but still has a word at its position.
  const std::vector<SynthWordEvent> events = {{1, 3, 0}, {2, 3, 100}, {2, 3, 200}, {5, 0, 250}, {5, 2, 300}};
  EXPECT_EQ(AssignWordEvents("3.5 ok", events), (std::vector<int>{0, 0, 1, -1, 2}));
  EXPECT_EQ(WordsAtEventPositions("3.5 ok", events), (std::vector<int>{0, 0, 0, 2, 2}));
  EXPECT_EQ(AssignWordEvents("", events), (std::vector<int>(5, -1)));
}

}  // namespace
}  // namespace gesture::speech
