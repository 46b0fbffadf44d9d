#include "speech/stress_alignment.h"

#include <gtest/gtest.h>

namespace gesture::speech {
namespace {

// At 1000 Hz one sample is one millisecond, which keeps expected times readable.
constexpr int kRate = 1000;

// Timings as word_alignment would give them for these events (stress alignment only reads start/end).
std::vector<WordTiming> Timings(std::vector<std::pair<double, double>> spans) {
  std::vector<WordTiming> out;
  for (const auto& [start, end] : spans) out.push_back({.start_ms = start, .end_ms = end});
  return out;
}

SynthPhonemeEvent Ph(int word_event, int position, int64_t sample, std::string name) {
  return {.word_event = word_event, .text_position = position, .sample = sample, .name = std::move(name)};
}

struct Expected {
  int word_index;
  double time_ms;
  int level;
};

void ExpectSyllables(const StressAlignment& got, const std::vector<Expected>& expected) {
  ASSERT_EQ(got.syllables.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(got.syllables[i].word_index, expected[i].word_index) << i;
    EXPECT_DOUBLE_EQ(got.syllables[i].time_ms, expected[i].time_ms) << i;
    EXPECT_EQ(got.syllables[i].level, expected[i].level) << i;
  }
}

// "the walk into": espeak-ng's words ð_ə w_ˈɔː_k ˌɪ_n_t_ʊ, one word event each.
const std::string kText = "the walk into";
const std::vector<SynthWordEvent> kWordEvents = {{1, 3, 0}, {5, 4, 100}, {10, 4, 300}};
const std::vector<WordTiming> kTimings = Timings({{0, 100}, {100, 300}, {300, 500}});
const std::string kPhonemeString = "ð_ə w_ˈɔː_k ˌɪ_n_t_ʊ\n";

std::vector<SynthPhonemeEvent> WalkPhonemes() {
  return {Ph(0, 1, 10, "ð"),   Ph(0, 1, 50, "ə"),   Ph(0, 5, 95, ""),    // a pause
          Ph(1, 5, 100, "w"),  Ph(1, 5, 140, "ɔː"), Ph(1, 5, 250, "k"),  // stressed ɔː at 140
          Ph(2, 10, 300, "ɪ"), Ph(2, 10, 340, "n"), Ph(2, 10, 380, "t"), Ph(2, 10, 420, "ʊ")};
}

TEST(StressAlignmentTest, StressMarksGetTheTimeOfTheirPhonemeEvent) {
  const StressAlignment s = AlignStress(kText, kWordEvents, kTimings, kPhonemeString, WalkPhonemes(), kRate);
  // "the" has no mark; "walk" primary on ɔː; "into" secondary on its first vowel.
  ExpectSyllables(s, {{1, 140, 2}, {2, 300, 1}});
  EXPECT_EQ(s.unaligned_words, 0);
}

TEST(StressAlignmentTest, WordWhosePhonemesDifferIsLeftWithoutStressAndCounted) {
  std::vector<SynthPhonemeEvent> phonemes = WalkPhonemes();
  phonemes[4].name = "ɑː";  // the audio's "walk" no longer spells the string's
  const StressAlignment s = AlignStress(kText, kWordEvents, kTimings, kPhonemeString, phonemes, kRate);
  ExpectSyllables(s, {{2, 300, 1}});
  EXPECT_EQ(s.unaligned_words, 1);
}

TEST(StressAlignmentTest, DroppedWordEventIsSkippedNotShifted) {
  // The event of "walk" was dropped: its phonemes follow the event of "the". Positional pairing would give
  // "into"'s stress to "walk"'s phonemes; the walk passes over "walk" and keeps "into".
  const std::vector<SynthWordEvent> events = {{1, 3, 0}, {10, 4, 300}};
  std::vector<SynthPhonemeEvent> phonemes = WalkPhonemes();
  for (auto& p : phonemes) {
    if (p.word_event == 1) p = Ph(0, 1, p.sample, p.name);
    if (p.word_event == 2) p.word_event = 1;
  }
  const StressAlignment s = AlignStress(kText, events, kTimings, kPhonemeString, phonemes, kRate);
  ExpectSyllables(s, {{2, 300, 1}});
  EXPECT_EQ(s.unaligned_words, 1);
}

TEST(StressAlignmentTest, ExtraEmptyWordEventsAndClauseLinesAreSkipped) {
  // espeak-ng adds a zero-length word event with only pauses at some clause ends; the next clause is a new line.
  const std::string text = "Walk. Into";
  const std::vector<SynthWordEvent> events = {{1, 4, 0}, {5, 0, 200}, {7, 4, 300}};
  const std::vector<SynthPhonemeEvent> phonemes = {Ph(0, 1, 0, "w"),   Ph(0, 1, 40, "ɔː"), Ph(0, 1, 150, "k"),
                                                   Ph(1, 5, 200, ""),  Ph(1, 5, 250, ""),  Ph(2, 7, 300, "ɪ"),
                                                   Ph(2, 7, 340, "n"), Ph(2, 7, 380, "t"), Ph(2, 7, 420, "ʊ")};
  const StressAlignment s =
      AlignStress(text, events, Timings({{0, 200}, {300, 500}}), "w_ˈɔː_k\nˈɪ_n_t_ʊ\n", phonemes, kRate);
  ExpectSyllables(s, {{0, 40, 2}, {1, 300, 2}});
  EXPECT_EQ(s.unaligned_words, 0);
}

TEST(StressAlignmentTest, NumberWithSeveralSpokenWordsKeepsAllItsStresses) {
  // "42 ok": "forty" and "two" are two word events inside "42"; both stresses belong to it.
  const std::string text = "42 ok";
  const std::vector<SynthWordEvent> events = {{1, 2, 0}, {2, 2, 300}, {4, 2, 500}};
  const std::vector<SynthPhonemeEvent> phonemes = {Ph(0, 1, 0, "f"),    Ph(0, 1, 60, "oːɹ"), Ph(0, 1, 200, "ɾ"),
                                                   Ph(0, 1, 240, "i"),  Ph(1, 2, 300, "t"),  Ph(1, 2, 360, "uː"),
                                                   Ph(2, 4, 500, "oʊ"), Ph(2, 4, 600, "k"),  Ph(2, 4, 640, "eɪ")};
  const StressAlignment s =
      AlignStress(text, events, Timings({{0, 500}, {500, 800}}), "f_ˈoːɹ_ɾ_i t_ˈuː ˌoʊ_k_ˈeɪ\n", phonemes, kRate);
  ExpectSyllables(s, {{0, 60, 2}, {0, 360, 2}, {1, 500, 1}, {1, 640, 2}});
}

TEST(StressAlignmentTest, OneSpokenWordForSeveralTextWordsGivesEachItsStress) {
  // "no one": espeak-ng speaks one word nˈoʊwˈʌn with one event; "one" is timed by interpolation from 200.
  const std::string text = "no one";
  const std::vector<SynthWordEvent> events = {{1, 2, 0}};
  const std::vector<SynthPhonemeEvent> phonemes = {Ph(0, 1, 0, "n"), Ph(0, 1, 50, "oʊ"), Ph(0, 1, 180, "w"),
                                                   Ph(0, 1, 230, "ʌ"), Ph(0, 1, 330, "n")};
  const StressAlignment s =
      AlignStress(text, events, Timings({{0, 200}, {200, 400}}), "n_ˈoʊ_w_ˈʌ_n\n", phonemes, kRate);
  ExpectSyllables(s, {{0, 50, 2}, {1, 230, 2}});
}

TEST(StressAlignmentTest, ZeroLengthWordEventTakesTheWordAtItsPosition) {
  // espeak-ng reports "Matrix" before a closing curly quote with length 0, which word_alignment ignores.
  const std::string text = "the \xE2\x80\x9CMatrix\xE2\x80\x9D now";
  const std::vector<SynthWordEvent> events = {{1, 3, 0}, {6, 0, 100}, {14, 3, 500}};
  const std::vector<SynthPhonemeEvent> phonemes = {Ph(0, 1, 0, "ð"),    Ph(0, 1, 50, "ə"),   Ph(1, 6, 100, "m"),
                                                   Ph(1, 6, 150, "eɪ"), Ph(1, 6, 250, "t"),  Ph(1, 6, 300, "ɹ"),
                                                   Ph(1, 6, 350, "ɪ"),  Ph(1, 6, 400, "k"),  Ph(1, 6, 430, "s"),
                                                   Ph(2, 14, 500, "n"), Ph(2, 14, 540, "aʊ")};
  const StressAlignment s = AlignStress(text, events, Timings({{0, 120}, {120, 500}, {500, 700}}),
                                        "ð_ə m_ˈeɪ_t_ɹ_ɪ_k_s\nn_ˈaʊ\n", phonemes, kRate);
  ExpectSyllables(s, {{1, 150, 2}, {2, 540, 2}});
}

TEST(StressAlignmentTest, PhonemeWithAnotherTextPositionLeavesItsWordUnaligned) {
  std::vector<SynthPhonemeEvent> phonemes = WalkPhonemes();
  phonemes[4].text_position = 10;  // ɔː claims to be spoken in "into"
  const StressAlignment s = AlignStress(kText, kWordEvents, kTimings, kPhonemeString, phonemes, kRate);
  ExpectSyllables(s, {{2, 300, 1}});
  EXPECT_EQ(s.unaligned_words, 1);
}

TEST(StressAlignmentTest, NothingToAlign) {
  const StressAlignment empty = AlignStress(kText, kWordEvents, kTimings, "", WalkPhonemes(), kRate);
  EXPECT_TRUE(empty.syllables.empty());
  EXPECT_EQ(empty.unaligned_words, 0);
  // Marks but no phoneme events (a backend that reports none): every stressed word is counted.
  const StressAlignment no_events = AlignStress(kText, kWordEvents, kTimings, kPhonemeString, {}, kRate);
  EXPECT_TRUE(no_events.syllables.empty());
  EXPECT_EQ(no_events.unaligned_words, 2);
}

}  // namespace
}  // namespace gesture::speech
