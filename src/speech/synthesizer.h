// Module speech: speech with word timings (espeak-ng in a child process), WAV, imported TextGrid/JSON timings.
// Speech synthesis with word timings: the interface the rest of the testbed uses, and its parameters.
//
// Usage:
//   auto synth = gesture::speech::MakeEspeakSynthesizer({.voice = "en-us", .rate_wpm = 160});
//   gesture::speech::Utterance u = synth->Synthesize("I don't know, maybe 42?");
//   gesture::speech::WriteWav("out/speech.wav", u.samples, u.sample_rate);
//   for (const auto& w : u.words) ...  // one WordTiming per text::SplitWords word, in order, start < end
//   for (const auto& s : u.stressed_syllables) ...  // where beats can land: s.time_ms in u.words[s.word_index]
//
// Reproducible: the same text and params give byte-identical samples and identical timings in every run (see
// espeak_synthesizer.h for how).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/types.h"

namespace gesture::speech {

struct SpeechParams {
  std::string voice = "en-us";  // espeak-ng voice name ("en-us", "en", "en-gb", "de", ...)
  int rate_wpm = 160;           // speaking rate, words per minute, 80..450
  int pitch = 50;               // base pitch, 0..100 (espeak-ng's scale; 50 = the voice's default)
  int pitch_range = 50;         // intonation range, 0..100 (0 = monotone)
  int volume = 100;             // amplitude, 0..200
  int word_gap_ms = 0;          // extra pause between words, 0..1000 ms (espeak-ng applies it in 10 ms steps)
  double timeout_s = 60.0;      // the synthesis child process is killed after this long
};

// Throws Error "speech.params" naming the field and the allowed range.
void ValidateSpeechParams(const SpeechParams& params);

// A stressed syllable of the spoken text, for placing beats (docs/speech.md, "Stressed syllables").
struct StressedSyllable {
  int word_index = 0;    // into Utterance::words
  double time_ms = 0.0;  // onset of the stressed vowel in the audio (the synthesizer's phoneme onset)
  int level = 0;         // 2 = primary stress, 1 = secondary (espeak-ng's ˌ, also on unreduced unstressed ones)
};

struct Utterance {
  std::string text;               // the UTF-8 text that was spoken (or that the imported timings belong to)
  int sample_rate = 0;            // Hz (espeak-ng: 22050)
  std::vector<int16_t> samples;   // mono PCM16
  std::vector<WordTiming> words;  // one per text::SplitWords(text) word, in order
  // Sorted by time; a word has none (unstressed function words), one or several (numbers, compounds). Empty for
  // backends that cannot tell.
  std::vector<StressedSyllable> stressed_syllables;
  // Words of the synthesizer's phoneme string whose stress could not be placed in the audio: left without stress.
  int unaligned_stress_words = 0;

  double duration_ms() const {
    return sample_rate > 0 ? 1000.0 * static_cast<double>(samples.size()) / sample_rate : 0.0;
  }
};

class Synthesizer {
 public:
  virtual ~Synthesizer() = default;
  // Throws Error "speech.text" for text that is not valid UTF-8 or has no words, "speech.synth" when the backend
  // fails, "speech.voice" for an unknown voice.
  virtual Utterance Synthesize(const std::string& text) const = 0;
  // "espeak-ng 1.51 voice=en-us rate=160 ..." for logs and output metadata.
  virtual std::string Describe() const = 0;
};

std::unique_ptr<Synthesizer> MakeEspeakSynthesizer(SpeechParams params = {});

}  // namespace gesture::speech
