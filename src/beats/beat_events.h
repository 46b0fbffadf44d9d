// Module beats: beat events of an utterance from its audio onsets, stressed syllables and word timings.
// Where in the speech a rhythmic beat (a small head nod or tilt) can land, and how strongly: the candidates the
// scheduler's beat layer picks from (docs/scheduling.md, "Beat layer"). No prediction-time audio is needed: the
// predictor never sees these; playback, which has the speech, does.
//
//   gesture::beats::BeatSpeech speech{.words = u.words, .mono = mono, .sample_rate = 22050, .stresses = s};
//   std::vector<gesture::BeatEvent> events = gesture::beats::DetectBeatEvents(speech);
//
// With audio, the candidates are the speech's onsets (the spectral-flux onsets of sync::DetectOnsets, the very
// onsets BEAT's Beat Consistency and AIST++'s BeatAlign measure against), each as strong as its onset strength,
// made stronger by a stressed syllable or a word onset close to it. Without audio, or with a track that has no
// onsets (imported timings without a recording get a silent one), they are the stressed syllables, or, without
// those, the word onsets, longer words stronger.
// Pure and deterministic.
#pragma once

#include <vector>

#include "core/types.h"
#include "sync_metrics/onsets.h"

namespace gesture::beats {

// A stressed syllable of the speech (espeak-ng reports them; imported timings have none).
struct Stress {
  int word_index = 0;
  double time_ms = 0.0;  // onset of the stressed vowel
  int level = 2;         // 2 primary, 1 secondary
};

struct BeatSpeech {
  std::vector<WordTiming> words;
  std::vector<float> mono;  // PCM in [-1, 1]; empty: no audio
  int sample_rate = 0;
  std::vector<Stress> stresses;  // by time; may be empty
};

struct BeatDetectParams {
  sync::OnsetParams onsets;     // librosa's defaults, as the synchrony metrics use them
  double onset_weight = 0.6;    // an onset's strength: onset_weight x its strength scaled to the utterance's max
  double stress_match_ms = 80;  // a stressed syllable this close to an onset marks it
  double primary_bonus = 0.4;   // added for a primary stress (secondary: half)
  double word_match_ms = 50;    // a word onset this close to an onset marks it
  double word_bonus = 0.15;
  // Without audio: a primary stress's strength (secondary: 60% of it), and a word onset's: word_base plus
  // word_per_letter per letter beyond two, up to word_max.
  double stress_strength = 0.8;
  double word_base = 0.3, word_per_letter = 0.08, word_max = 0.8;
};

// The beat events of the speech in time order, strengths in [0, 1]. Throws Error "beats.params" for negative
// weights or windows, and sync::OnsetStrength's errors for bad audio parameters.
std::vector<BeatEvent> DetectBeatEvents(const BeatSpeech& speech, const BeatDetectParams& params = {});

// The index of the word whose [start_ms, end_ms) contains time_ms, -1 in a pause.
int WordAt(const std::vector<WordTiming>& words, double time_ms);

}  // namespace gesture::beats
