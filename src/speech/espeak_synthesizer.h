// The espeak-ng backend of Synthesizer (libespeak-ng 1.51, Debian packages libespeak-ng-dev and espeak-ng-data;
// voices are found in the system default data path).
//
// Usage:
//   gesture::speech::EspeakSynthesizer synth({.voice = "en-us", .rate_wpm = 160});
//   gesture::speech::Utterance u = synth.Synthesize("Hello there, it's 42 degrees.");
//
// Reproducibility: espeak-ng keeps global state that makes a second synthesis in the same process differ (onsets
// shift by up to ~50 ms) and it cannot be re-initialized. So each Synthesize() call starts the helper program
// gesture-espeak-child (espeak_child_main.cc, with posix_spawn), which initializes espeak-ng, synthesizes the one
// utterance and streams samples, word and phoneme events and the phoneme string (stress marks:
// Utterance::stressed_syllables, stress_alignment.h) back over a pipe (espeak_stream.h); the calling process never
// loads espeak-ng. Every call therefore starts from the same state and gives byte-identical samples and identical
// timings. A new program rather than a fork of the caller: a forked child of a threaded process (the studio
// server, the Python module) may only call async-signal-safe functions, and espeak-ng allocates. So Synthesize
// may be called from any thread, several at once. The helper is killed after params.timeout_s.
#pragma once

#include <string>
#include <vector>

#include "speech/stress_alignment.h"
#include "speech/synthesizer.h"
#include "speech/word_alignment.h"

namespace gesture::speech {

// What espeak-ng produced, before mapping onto the text's words.
struct RawSynthesis {
  int sample_rate = 0;
  std::vector<int16_t> samples;
  std::vector<SynthWordEvent> word_events;
  std::vector<SynthPhonemeEvent> phoneme_events;
  std::string phoneme_string;  // what espeak-ng spoke, one line per clause, IPA with stress marks (stress_alignment.h)
};

// The helper program Synthesize starts: $GESTURE_ESPEAK_CHILD when set, else the path compiled in (this build
// tree's src/speech/gesture-espeak-child, or an installed copy: CMake GESTURE_ESPEAK_CHILD_PATH).
std::string EspeakHelperPath();

class EspeakSynthesizer : public Synthesizer {
 public:
  explicit EspeakSynthesizer(SpeechParams params = {});

  Utterance Synthesize(const std::string& text) const override;
  std::string Describe() const override;

  // One synthesis in a fresh child process (see above); no mapping onto words or stresses.
  RawSynthesis SynthesizeRaw(const std::string& text) const;

  const SpeechParams& params() const { return params_; }

 private:
  SpeechParams params_;
};

}  // namespace gesture::speech
