#include "speech/espeak_synthesizer.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <thread>

#include "core/error.h"
#include "speech/wav.h"
#include "support/scoped_env.h"
#include "support/temp_dir.h"
#include "text/words.h"

namespace gesture::speech {
namespace {

void ExpectWellFormed(const Utterance& u) {
  const auto text_words = text::SplitWords(u.text);
  ASSERT_EQ(u.words.size(), text_words.size()) << u.text;
  for (size_t i = 0; i < u.words.size(); ++i) {
    EXPECT_EQ(u.words[i].text, text_words[i].text);
    EXPECT_EQ(u.words[i].char_begin, text_words[i].char_begin);
    EXPECT_EQ(u.words[i].char_end, text_words[i].char_end);
    EXPECT_LT(u.words[i].start_ms, u.words[i].end_ms) << u.words[i].text;
    EXPECT_GE(u.words[i].start_ms, 0.0);
    EXPECT_LE(u.words[i].end_ms, u.duration_ms() + 1e-9);
    if (i > 0) {
      EXPECT_LE(u.words[i - 1].end_ms, u.words[i].start_ms + 1e-9) << u.words[i].text;
    }
  }
  EXPECT_EQ(u.unaligned_stress_words, 0) << u.text;
  for (size_t i = 0; i < u.stressed_syllables.size(); ++i) {
    const StressedSyllable& s = u.stressed_syllables[i];
    EXPECT_GE(s.word_index, 0);
    EXPECT_LT(s.word_index, static_cast<int>(u.words.size()));
    EXPECT_TRUE(s.level == 1 || s.level == 2) << s.level;
    EXPECT_GE(s.time_ms, 0.0);
    EXPECT_LT(s.time_ms, u.duration_ms());
    if (i > 0) {
      EXPECT_LE(u.stressed_syllables[i - 1].time_ms, s.time_ms);
      EXPECT_LE(u.stressed_syllables[i - 1].word_index, s.word_index);
    }
  }
}

// The stressed syllables of word `word`, in time order.
std::vector<StressedSyllable> StressesOf(const Utterance& u, int word) {
  std::vector<StressedSyllable> out;
  for (const auto& s : u.stressed_syllables) {
    if (s.word_index == word) out.push_back(s);
  }
  return out;
}

void ExpectInsideWord(const Utterance& u, const StressedSyllable& s) {
  const WordTiming& w = u.words[static_cast<size_t>(s.word_index)];
  EXPECT_GE(s.time_ms, w.start_ms) << w.text;
  EXPECT_LT(s.time_ms, w.end_ms) << w.text;
}

TEST(EspeakSynthesizerTest, SameTextGivesIdenticalAudioAndTimings) {
  const EspeakSynthesizer synth;
  const std::string text = "The quick brown fox, honestly, jumped over 12 lazy dogs.";
  const Utterance a = synth.Synthesize(text);
  // Another utterance in between: in one process espeak-ng's state would carry over and shift onsets.
  synth.Synthesize("Something else entirely, to disturb any state.");
  const Utterance b = synth.Synthesize(text);
  EXPECT_EQ(a.sample_rate, 22050);
  EXPECT_GT(a.samples.size(), 22050u);  // more than a second of speech
  EXPECT_EQ(EncodeWav(a.samples, a.sample_rate), EncodeWav(b.samples, b.sample_rate));
  ASSERT_EQ(a.words.size(), b.words.size());
  for (size_t i = 0; i < a.words.size(); ++i) {
    EXPECT_EQ(a.words[i].start_ms, b.words[i].start_ms);
    EXPECT_EQ(a.words[i].end_ms, b.words[i].end_ms);
  }
  ExpectWellFormed(a);
}

TEST(EspeakSynthesizerTest, EveryWordOfHardSentencesGetsATiming) {
  const EspeakSynthesizer synth;
  for (const std::string text : {"I don't know; we're here, aren't we?", "It costs $1,234.50, about 3.5 times more.",
                                 "Dr. Smith arrived at 10:30 -- e.g. U.S.A. time!",
                                 "Café naïve \xE2\x80\x94 \xC3\xBC"
                                 "ber cool. \xE2\x80\x9CYes,\xE2\x80\x9D she said."}) {
    ExpectWellFormed(synth.Synthesize(text));
  }
}

TEST(EspeakSynthesizerTest, NumberSpansItsSpokenWordsAndUtf8WordsGetTheirOwnEvent) {
  const EspeakSynthesizer synth;
  const Utterance u = synth.Synthesize("I have 42 apples");
  ASSERT_EQ(u.words.size(), 4u);
  // "forty two" takes clearly longer than the single syllable "I".
  EXPECT_GT(u.words[2].end_ms - u.words[2].start_ms, 2 * (u.words[0].end_ms - u.words[0].start_ms));

  // Each word of a non-ASCII sentence starts exactly at one of espeak-ng's own word events: the code-point to
  // byte conversion found the right word (with byte positions "test" would land inside "日本語").
  const std::string text = "Ünïcödé 日本語 test";
  const RawSynthesis raw = synth.SynthesizeRaw(text);
  const Utterance v = synth.Synthesize(text);
  ASSERT_EQ(v.words.size(), 3u);
  double test_event_ms = -1.0;
  for (const auto& e : raw.word_events) {
    if (e.text_position == 13) test_event_ms = 1000.0 * static_cast<double>(e.sample) / raw.sample_rate;  // "test"
  }
  EXPECT_DOUBLE_EQ(v.words[2].start_ms, test_event_ms);
}

TEST(EspeakSynthesizerTest, ContentWordsGetOnePrimaryStressOnTheirStressedVowel) {
  const Utterance u = EspeakSynthesizer().Synthesize("The enormous elephant walked into the kitchen.");
  ExpectWellFormed(u);
  ASSERT_EQ(u.words.size(), 7u);
  EXPECT_TRUE(StressesOf(u, 0).empty());    // "The"
  EXPECT_TRUE(StressesOf(u, 5).empty());    // "the"
  for (const int content : {1, 2, 3, 6}) {  // enormous elephant walked kitchen
    const auto stresses = StressesOf(u, content);
    ASSERT_EQ(stresses.size(), 1u) << u.words[static_cast<size_t>(content)].text;
    EXPECT_EQ(stresses[0].level, 2);
    ExpectInsideWord(u, stresses[0]);
  }
  // The time is the vowel's, not the word's: "enormous" is stressed on its second syllable (ɪnˈoːɹməs), "walked"
  // after its w; "elephant" starts with its stressed vowel.
  EXPECT_GT(StressesOf(u, 1)[0].time_ms - u.words[1].start_ms, 80.0);
  EXPECT_GT(StressesOf(u, 3)[0].time_ms - u.words[3].start_ms, 40.0);
  EXPECT_NEAR(StressesOf(u, 2)[0].time_ms, u.words[2].start_ms, 5.0);
  // "into" carries espeak-ng's secondary mark (ˌɪntʊ).
  const auto into = StressesOf(u, 4);
  ASSERT_EQ(into.size(), 1u);
  EXPECT_EQ(into[0].level, 1);
  ASSERT_EQ(u.stressed_syllables.size(), 5u);
  for (size_t i = 1; i < u.stressed_syllables.size(); ++i) {
    EXPECT_LT(u.stressed_syllables[i - 1].time_ms, u.stressed_syllables[i].time_ms);
  }
}

TEST(EspeakSynthesizerTest, SecondaryStressPrecedesPrimaryInsideAWord) {
  // "photographic" is fˌoʊɾəɡɹˈæfɪk: secondary on the first syllable, primary on the third.
  const Utterance u = EspeakSynthesizer().Synthesize("A photographic memory.");
  ExpectWellFormed(u);
  ASSERT_EQ(u.words.size(), 3u);
  const auto stresses = StressesOf(u, 1);
  ASSERT_EQ(stresses.size(), 2u);
  EXPECT_EQ(stresses[0].level, 1);
  EXPECT_EQ(stresses[1].level, 2);
  EXPECT_GT(stresses[1].time_ms - stresses[0].time_ms, 150.0);  // two syllables apart
  for (const auto& s : stresses) ExpectInsideWord(u, s);
}

TEST(EspeakSynthesizerTest, NumberGetsTheStressesOfItsSpokenWords) {
  const Utterance u = EspeakSynthesizer().Synthesize("I have 42 apples");
  ExpectWellFormed(u);
  ASSERT_EQ(u.words.size(), 4u);
  EXPECT_TRUE(StressesOf(u, 1).empty());  // "have"
  const auto number = StressesOf(u, 2);   // fˈoːɹɾi tˈuː
  ASSERT_EQ(number.size(), 2u);
  for (const auto& s : number) {
    EXPECT_EQ(s.level, 2);
    ExpectInsideWord(u, s);
  }
  EXPECT_GT(number[1].time_ms - number[0].time_ms, 150.0);
  ASSERT_EQ(StressesOf(u, 3).size(), 1u);  // "apples"
}

TEST(EspeakSynthesizerTest, SameTextGivesIdenticalStresses) {
  const EspeakSynthesizer synth;
  const std::string text = "Honestly, the photographer arrived at 10:30, didn't she?";
  const Utterance a = synth.Synthesize(text);
  synth.Synthesize("Something else entirely, to disturb any state.");
  const Utterance b = synth.Synthesize(text);
  ASSERT_FALSE(a.stressed_syllables.empty());
  ASSERT_EQ(a.stressed_syllables.size(), b.stressed_syllables.size());
  for (size_t i = 0; i < a.stressed_syllables.size(); ++i) {
    EXPECT_EQ(a.stressed_syllables[i].word_index, b.stressed_syllables[i].word_index);
    EXPECT_EQ(a.stressed_syllables[i].time_ms, b.stressed_syllables[i].time_ms);
    EXPECT_EQ(a.stressed_syllables[i].level, b.stressed_syllables[i].level);
  }
}

TEST(EspeakSynthesizerTest, RawSynthesisCarriesThePhonemesOfWhatWasSpoken) {
  const RawSynthesis raw = EspeakSynthesizer().SynthesizeRaw("The kitchen.");
  // One line per clause, with the separator and stress marks; phoneme events follow their word events.
  EXPECT_EQ(raw.phoneme_string, "ð_ə k_ˈɪ_tʃ_ə_n\n");
  ASSERT_EQ(raw.word_events.size(), 2u);
  std::string kitchen;
  for (const auto& p : raw.phoneme_events) {
    EXPECT_GE(p.word_event, 0);
    if (p.word_event == 1 && !p.name.empty()) kitchen += p.name + " ";
  }
  EXPECT_EQ(kitchen, "k ɪ tʃ ə n ");
}

TEST(EspeakSynthesizerTest, PauseAtCommaEndsTheWordEarly) {
  const Utterance u = EspeakSynthesizer().Synthesize("Hello, world.");
  ASSERT_EQ(u.words.size(), 2u);
  EXPECT_LT(u.words[0].end_ms + 50.0, u.words[1].start_ms);  // the comma pause lies between them
}

TEST(EspeakSynthesizerTest, RateChangesDuration) {
  const std::string text = "This sentence is spoken at two different rates.";
  const double slow = EspeakSynthesizer({.rate_wpm = 120}).Synthesize(text).words.back().end_ms;
  const double fast = EspeakSynthesizer({.rate_wpm = 240}).Synthesize(text).words.back().end_ms;
  EXPECT_GT(slow, 1.5 * fast);
}

TEST(EspeakSynthesizerTest, SameResultWhileAnotherThreadAllocates) {
  // The helper is started while a worker thread keeps taking the malloc lock.
  const EspeakSynthesizer synth;
  const std::string text = "Threads should not change a single sample.";
  const Utterance alone = synth.Synthesize(text);
  std::atomic<bool> stop{false};
  std::thread worker([&stop] {
    while (!stop.load()) {
      std::vector<int> garbage(4096, 1);
      std::this_thread::yield();
    }
  });
  const Utterance busy = synth.Synthesize(text);
  stop = true;
  worker.join();
  EXPECT_EQ(alone.samples, busy.samples);
}

// The studio server synthesizes from its request threads: a forked child of a threaded process could hang on a
// lock another thread held (it did under ASan), a started program cannot.
TEST(EspeakSynthesizerTest, SeveralThreadsSynthesizeAtOnceAndAgree) {
  const EspeakSynthesizer synth;
  const std::string text = "Four voices speak the same words together.";
  const Utterance alone = synth.Synthesize(text);
  std::vector<std::optional<Utterance>> results(4);
  std::vector<std::thread> threads;
  for (auto& result : results) threads.emplace_back([&synth, &text, &result] { result = synth.Synthesize(text); });
  for (std::thread& t : threads) t.join();
  for (const auto& result : results) {
    ASSERT_TRUE(result.has_value());
    EXPECT_EQ(result->samples, alone.samples);
    ASSERT_EQ(result->words.size(), alone.words.size());
    for (size_t i = 0; i < alone.words.size(); ++i) EXPECT_EQ(result->words[i].start_ms, alone.words[i].start_ms);
  }
}

std::string SynthesisError(const std::string& text = "hello there") {
  try {
    EspeakSynthesizer({.timeout_s = 2.0}).Synthesize(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// A stand-in helper: a shell script with `body`, in a fresh folder.
std::string FakeHelper(const std::string& name, const std::string& body) {
  const std::string path = testing::TempDir("espeak_helper_" + name) + "/helper.sh";
  testing::WriteBytes(path, "#!/bin/sh\n" + body + "\n");
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

TEST(EspeakSynthesizerTest, TheHelperIsFoundOrNamed) {
  EXPECT_TRUE(std::filesystem::exists(EspeakHelperPath())) << EspeakHelperPath();
  const testing::ScopedEnv missing("GESTURE_ESPEAK_CHILD", "/nonexistent/gesture-espeak-child");
  EXPECT_EQ(EspeakHelperPath(), "/nonexistent/gesture-espeak-child");
  EXPECT_EQ(SynthesisError(),
            "[gesture.speech.synth] cannot start the espeak-ng helper /nonexistent/gesture-espeak-child: No such file "
            "or directory (the build target gesture_espeak_child; $GESTURE_ESPEAK_CHILD names another)");
}

TEST(EspeakSynthesizerTest, AHelperThatFailsOrHangsIsReported) {
  {
    const testing::ScopedEnv env("GESTURE_ESPEAK_CHILD", FakeHelper("exit", "cat > /dev/null; exit 3"));
    EXPECT_EQ(SynthesisError(), "[gesture.speech.synth] espeak-ng helper exited with status 3 without output");
  }
  {
    const testing::ScopedEnv env("GESTURE_ESPEAK_CHILD", FakeHelper("garbage", "echo nonsense-that-is-no-stream"));
    EXPECT_EQ(SynthesisError(), "[gesture.speech.synth] espeak-ng helper wrote garbage");
  }
  {
    const testing::ScopedEnv env("GESTURE_ESPEAK_CHILD", FakeHelper("hang", "exec sleep 30"));
    const auto start = std::chrono::steady_clock::now();
    EXPECT_NE(SynthesisError().find("[gesture.speech.timeout]"), std::string::npos);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));  // killed, not waited for
  }
  {
    // The real helper, handed a bad argument by a wrapper: its own failure record comes through.
    const std::string real = EspeakHelperPath();
    const testing::ScopedEnv env("GESTURE_ESPEAK_CHILD",
                                 FakeHelper("bad_argument", "exec '" + real + "' \"$1\" fast 50 50 100 0"));
    EXPECT_EQ(SynthesisError(),
              "[gesture.speech.synth] gesture-espeak-child: rate_wpm: expected an integer, got 'fast'");
  }
}

TEST(EspeakSynthesizerTest, TheHelperRunByHandPrintsItsUsage) {
  const std::string command = "'" + EspeakHelperPath() + "' 2>&1 < /dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[512];
  while (const size_t n = std::fread(buffer, 1, sizeof(buffer), pipe)) output.append(buffer, n);
  const int status = ::pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(output.find("usage: gesture-espeak-child VOICE RATE_WPM"), std::string::npos) << output;
}

TEST(EspeakSynthesizerTest, ErrorsAreSpecific) {
  try {
    EspeakSynthesizer({.voice = "no-such-voice"}).Synthesize("hello");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "speech.voice");
    EXPECT_NE(e.message().find("no-such-voice"), std::string::npos);
  }
  EXPECT_THROW(EspeakSynthesizer({.rate_wpm = 10}), Error);
  try {
    EspeakSynthesizer().Synthesize("... !!");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "speech.text");
  }
  try {
    EspeakSynthesizer().Synthesize("bad \xC3 utf8");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "speech.text");
    EXPECT_NE(e.message().find("byte 4"), std::string::npos);
  }
}

// Issue 25: the limits of an utterance are checked before espeak-ng runs (a 200,000-word text ran for minutes).
TEST(EspeakSynthesizerTest, OverLongTextsAndWordsAreRefusedBeforeSynthesis) {
  std::string many;
  for (int i = 0; i < 200000; ++i) many += "word ";
  const auto start = std::chrono::steady_clock::now();
  try {
    EspeakSynthesizer().Synthesize(many);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "[gesture.speech.text] text: text has 200000 words; at most 10000 words are accepted in one utterance "
              "(split it into several)");
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
  try {
    EspeakSynthesizer().Synthesize("a " + std::string(300, 'b'));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "[gesture.speech.text] text: word 1 ('" + std::string(40, 'b') +
                                         "...') is 300 bytes long; at most 256 bytes per word are accepted");
  }
  try {
    EspeakSynthesizer().Synthesize("sur \xED\xA0\x80 rogate");  // passed the old check, which allowed surrogates
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "[gesture.speech.text] text: text is not UTF-8: invalid UTF-8 at byte 4 (a UTF-16 surrogate)");
  }
}

}  // namespace
}  // namespace gesture::speech
