// Beat events: audio onsets of synthetic tone bursts, the stress and word bonuses, the fallbacks without audio
// (stresses, then word onsets), parameter errors and WordAt.
#include "beats/beat_events.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/error.h"

namespace gesture::beats {
namespace {

constexpr int kRate = 22050;
constexpr double kHopMs = 1000.0 * 512 / kRate;  // one onset frame

// A burst starts on an onset frame: how much of its rise falls into the first frame that sees it depends on
// where it starts between two frames, so bursts that start alike differ only by their loudness.
struct Burst {
  int start_frame;
  double gain;
  double start_ms() const { return 1000.0 * start_frame * 512 / kRate; }
};

// Silence with 440 Hz bursts of 150 ms, each faded out over its last 50 ms (an abrupt end would be an onset too).
std::vector<float> Bursts(double duration_s, const std::vector<Burst>& bursts) {
  std::vector<float> y(static_cast<size_t>(std::lround(duration_s * kRate)), 0.0f);
  const int length = kRate * 15 / 100, fade = kRate / 20;
  for (const Burst& b : bursts) {
    const int begin = b.start_frame * 512;
    for (int i = 0; i < length; ++i) {
      const double envelope = i < length - fade ? 1.0
                                                : 0.5 + 0.5 * std::cos(std::numbers::pi * (i - (length - fade)) / fade);
      y[static_cast<size_t>(begin + i)] =
          static_cast<float>(b.gain * envelope * std::sin(2.0 * std::numbers::pi * 440.0 * i / kRate));
    }
  }
  return y;
}

// Three bursts (at about 0.51, 1.23 and 2.02 s), the middle one loudest.
const std::vector<Burst> kBursts = {{22, 0.1}, {53, 0.6}, {87, 0.25}};

BeatSpeech AudioOnly() { return {.mono = Bursts(3.0, kBursts), .sample_rate = kRate}; }

WordTiming Word(const std::string& text, double start_ms, double end_ms) {
  return {.text = text, .start_ms = start_ms, .end_ms = end_ms};
}

TEST(BeatEventsTest, AudioOnsetsLandAtTheBurstsStrongestWhereLoudest) {
  const std::vector<BeatEvent> events = DetectBeatEvents(AudioOnly());
  ASSERT_EQ(events.size(), kBursts.size());
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_GE(events[i].time_ms, kBursts[i].start_ms()) << i;
    EXPECT_LE(events[i].time_ms, kBursts[i].start_ms() + kHopMs + 1e-9) << i;  // at most one frame later
    EXPECT_EQ(events[i].source, "onset") << i;
    EXPECT_EQ(events[i].word_index, -1) << "no words: every event is in a pause";
    EXPECT_GT(events[i].strength, 0.0) << i;
    EXPECT_LE(events[i].strength, 1.0) << i;
  }
  // onset_weight x envelope / the utterance's largest: the loudest burst gets exactly onset_weight.
  EXPECT_DOUBLE_EQ(events[1].strength, BeatDetectParams{}.onset_weight);
  EXPECT_LT(events[0].strength, events[2].strength);
  EXPECT_LT(events[2].strength, events[1].strength);
  // The weight scales every onset alike.
  const std::vector<BeatEvent> half = DetectBeatEvents(AudioOnly(), {.onset_weight = 0.3});
  ASSERT_EQ(half.size(), events.size());
  for (size_t i = 0; i < events.size(); ++i) EXPECT_NEAR(half[i].strength, 0.5 * events[i].strength, 1e-12) << i;
}

TEST(BeatEventsTest, AStressNearAnOnsetAddsItsBonusAndNamesTheSource) {
  const std::vector<BeatEvent> plain = DetectBeatEvents(AudioOnly());
  ASSERT_EQ(plain.size(), 3u);
  BeatSpeech speech = AudioOnly();
  // A primary stress 60 ms after the first onset, a secondary one 70 ms before the third, a primary one 85 ms
  // after the second (beyond stress_match_ms = 80).
  speech.stresses = {{.word_index = 0, .time_ms = plain[0].time_ms + 60, .level = 2},
                     {.word_index = 1, .time_ms = plain[1].time_ms + 85, .level = 2},
                     {.word_index = 2, .time_ms = plain[2].time_ms - 70, .level = 1}};
  const std::vector<BeatEvent> events = DetectBeatEvents(speech);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].source, "stress");
  EXPECT_NEAR(events[0].strength, plain[0].strength + 0.4, 1e-12);
  EXPECT_EQ(events[1].source, "onset");
  EXPECT_DOUBLE_EQ(events[1].strength, plain[1].strength);
  EXPECT_EQ(events[2].source, "stress");
  EXPECT_NEAR(events[2].strength, plain[2].strength + 0.2, 1e-12) << "a secondary stress adds half the bonus";
  for (size_t i = 0; i < events.size(); ++i) EXPECT_DOUBLE_EQ(events[i].time_ms, plain[i].time_ms) << i;
}

TEST(BeatEventsTest, AWordOnsetNearAnOnsetAddsTheWordBonusAndStrengthsStayInZeroToOne) {
  const std::vector<BeatEvent> plain = DetectBeatEvents(AudioOnly());
  ASSERT_EQ(plain.size(), 3u);
  BeatSpeech speech = AudioOnly();
  // A word 40 ms before the first onset (within word_match_ms = 50), one 60 ms after the third (beyond it), one
  // starting on the loudest onset, which also has a primary stress: 0.6 + 0.4 + 0.15 is clamped to 1.
  speech.words = {Word("one", plain[0].time_ms - 40, plain[0].time_ms + 200),
                  Word("two", plain[1].time_ms, plain[1].time_ms + 200),
                  Word("three", plain[2].time_ms + 60, plain[2].time_ms + 300)};
  speech.stresses = {{.word_index = 1, .time_ms = plain[1].time_ms + 10, .level = 2}};
  const std::vector<BeatEvent> events = DetectBeatEvents(speech);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_NEAR(events[0].strength, plain[0].strength + 0.15, 1e-12);
  EXPECT_EQ(events[0].source, "onset") << "a word onset adds strength but does not name the source";
  EXPECT_EQ(events[0].word_index, 0);
  EXPECT_EQ(events[1].strength, 1.0);
  EXPECT_EQ(events[1].source, "stress");
  EXPECT_EQ(events[1].word_index, 1);
  EXPECT_DOUBLE_EQ(events[2].strength, plain[2].strength);
  EXPECT_EQ(events[2].word_index, -1) << "60 ms before its word starts: a pause";
}

TEST(BeatEventsTest, WithoutAudioTheStressesAreTheEventsSortedByTime) {
  BeatSpeech speech;
  speech.words = {Word("never", 100, 500), Word("again", 600, 1000)};
  speech.stresses = {{.word_index = 1, .time_ms = 700, .level = 1}, {.word_index = 0, .time_ms = 180, .level = 2}};
  const std::vector<BeatEvent> events = DetectBeatEvents(speech);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_DOUBLE_EQ(events[0].time_ms, 180.0);
  EXPECT_DOUBLE_EQ(events[0].strength, 0.8);
  EXPECT_EQ(events[0].source, "stress");
  EXPECT_EQ(events[0].word_index, 0);
  EXPECT_DOUBLE_EQ(events[1].time_ms, 700.0);
  EXPECT_DOUBLE_EQ(events[1].strength, 0.6 * 0.8) << "a secondary stress: 60% of a primary";
  EXPECT_EQ(events[1].word_index, 1);
  // Samples without a rate are no audio either.
  speech.mono = std::vector<float>(1000, 0.5f);
  speech.sample_rate = 0;
  const std::vector<BeatEvent> no_rate = DetectBeatEvents(speech);
  ASSERT_EQ(no_rate.size(), 2u);
  EXPECT_EQ(no_rate[0].source, "stress");
  // The strength is clamped: stress_strength 2 gives 1.
  EXPECT_EQ(DetectBeatEvents(speech, {.stress_strength = 2.0})[0].strength, 1.0);
}

TEST(BeatEventsTest, WithoutAudioOrStressesTheWordOnsetsLongerWordsStronger) {
  BeatSpeech speech;
  speech.words = {Word("a", 100, 150), Word("don't", 200, 400), Word("wonder", 450, 800),
                  Word("extraordinarily", 900, 1600)};
  const std::vector<BeatEvent> events = DetectBeatEvents(speech);
  ASSERT_EQ(events.size(), 4u);
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_DOUBLE_EQ(events[i].time_ms, speech.words[i].start_ms) << i;
    EXPECT_EQ(events[i].source, "word") << i;
    EXPECT_EQ(events[i].word_index, static_cast<int>(i));
  }
  // word_base 0.3 + 0.08 per letter beyond two, up to word_max 0.8; the apostrophe is no letter.
  EXPECT_DOUBLE_EQ(events[0].strength, 0.3);
  EXPECT_DOUBLE_EQ(events[1].strength, 0.3 + 0.08 * 2);
  EXPECT_DOUBLE_EQ(events[2].strength, 0.3 + 0.08 * 4);
  EXPECT_DOUBLE_EQ(events[3].strength, 0.8);
  EXPECT_TRUE(DetectBeatEvents(BeatSpeech{}).empty());
}

// A silent track (imported timings without a recording) has no onsets: the stresses, or the word onsets.
TEST(BeatEventsTest, SilentAudioFallsBack) {
  BeatSpeech speech{.mono = std::vector<float>(2 * kRate, 0.0f), .sample_rate = kRate};
  speech.words = {Word("quiet", 300, 700), Word("please", 800, 1200)};
  const std::vector<BeatEvent> words = DetectBeatEvents(speech);
  ASSERT_EQ(words.size(), 2u);
  EXPECT_EQ(words[0].source, "word");
  EXPECT_DOUBLE_EQ(words[1].time_ms, 800.0);
  speech.stresses = {{.word_index = 1, .time_ms = 850, .level = 2}};
  const std::vector<BeatEvent> stresses = DetectBeatEvents(speech);
  ASSERT_EQ(stresses.size(), 1u);
  EXPECT_EQ(stresses[0].source, "stress");
  EXPECT_DOUBLE_EQ(stresses[0].time_ms, 850.0);
}

TEST(BeatEventsTest, AudioEventsAreSortedByTime) {
  BeatSpeech speech{.mono = Bursts(4.0, {{13, 0.4}, {39, 0.2}, {60, 0.5}, {95, 0.3}, {133, 0.6}}),
                    .sample_rate = kRate};
  const std::vector<BeatEvent> events = DetectBeatEvents(speech);
  ASSERT_EQ(events.size(), 5u);
  EXPECT_TRUE(std::is_sorted(events.begin(), events.end(),
                             [](const BeatEvent& a, const BeatEvent& b) { return a.time_ms < b.time_ms; }));
}

TEST(BeatEventsTest, NegativeOrNonFiniteParametersNameTheField) {
  const std::vector<std::pair<std::string, double BeatDetectParams::*>> fields = {
      {"onset_weight", &BeatDetectParams::onset_weight},
      {"stress_match_ms", &BeatDetectParams::stress_match_ms},
      {"primary_bonus", &BeatDetectParams::primary_bonus},
      {"word_match_ms", &BeatDetectParams::word_match_ms},
      {"word_bonus", &BeatDetectParams::word_bonus},
      {"stress_strength", &BeatDetectParams::stress_strength},
      {"word_base", &BeatDetectParams::word_base},
      {"word_per_letter", &BeatDetectParams::word_per_letter},
      {"word_max", &BeatDetectParams::word_max}};
  for (const auto& [name, member] : fields) {
    for (double bad : {-0.01, std::nan(""), std::numeric_limits<double>::infinity()}) {
      BeatDetectParams p;
      p.*member = bad;
      try {
        DetectBeatEvents(BeatSpeech{}, p);
        ADD_FAILURE() << name << " = " << bad << " was accepted";
      } catch (const Error& e) {
        EXPECT_EQ(e.id(), "beats.params") << name;
        EXPECT_EQ(e.where().field, name);
        EXPECT_EQ(e.message(), "must be a finite number >= 0") << name;
      }
    }
    BeatDetectParams zero;
    zero.*member = 0.0;
    EXPECT_NO_THROW(DetectBeatEvents(BeatSpeech{}, zero)) << name;
  }
  // The onset parameters are sync::OnsetStrength's, with its errors.
  BeatDetectParams p;
  p.onsets.n_fft = 1000;
  try {
    DetectBeatEvents(AudioOnly(), p);
    ADD_FAILURE() << "n_fft 1000 was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "sync.params");
    EXPECT_EQ(e.where().field, "n_fft");
  }
}

TEST(BeatEventsTest, WordAtFindsTheWordOrAPause) {
  const std::vector<WordTiming> words = {Word("so", 100, 300), Word("much", 300, 600), Word("later", 900, 1300)};
  EXPECT_EQ(WordAt(words, 50), -1) << "before the first word";
  EXPECT_EQ(WordAt(words, 100), 0) << "a word's start is inside it";
  EXPECT_EQ(WordAt(words, 299.9), 0);
  EXPECT_EQ(WordAt(words, 300), 1) << "its end is the next word's start";
  EXPECT_EQ(WordAt(words, 600), -1) << "its end is not inside it";
  EXPECT_EQ(WordAt(words, 750), -1) << "the pause between words";
  EXPECT_EQ(WordAt(words, 1000), 2);
  EXPECT_EQ(WordAt(words, 1300), -1) << "after the last word";
  EXPECT_EQ(WordAt({}, 100), -1);
}

}  // namespace
}  // namespace gesture::beats
