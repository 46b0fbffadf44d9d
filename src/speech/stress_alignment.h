// Places the stressed syllables of a synthesis in its audio: espeak-ng's phoneme string of what it spoke (with
// stress marks, no times) is matched word by word against its phoneme events (times, no stress marks). Pure
// function of its inputs, so it is tested without running a synthesizer.
//
// Usage:
//   std::vector<WordTiming> words = AlignWordEvents(text, raw.word_events, raw.samples, raw.sample_rate);
//   StressAlignment s = AlignStress(text, raw.word_events, words, raw.phoneme_string, raw.phoneme_events,
//                                   raw.sample_rate);
//
// Rules (docs/speech.md, "Stressed syllables"):
//  1. The phoneme string holds one line per clause, words separated by ' ', phonemes by kPhonemeSeparator, and
//     'ˈ' (primary) or 'ˌ' (secondary) right before a stressed syllable's phoneme. espeak-ng starts a word of the
//     string exactly where it emits a word event, so its n-th word is spoken in the phoneme events that follow
//     the n-th word event.
//  2. A word and an event group match when the word's phonemes, stress marks and separators removed, spell
//     exactly the names of the group's phoneme events (pauses, whose names are empty, ignored). Each stress mark
//     must then lie where one of the events starts (else the word is unaligned); that event's sample is the
//     syllable's time.
//  3. Where a pair does not match (a dropped or extra event), the nearest matching pair within kResyncWindow
//     words on either side that is also followed by a matching pair (or by the end) continues the walk; the
//     words passed over get no stress. A word with a stress mark that got none is counted in unaligned_words.
//  4. A syllable's word is its word event's (word_alignment.h rules 1 and 2, AssignWordEvents; the event has
//     the same text position as its phonemes). espeak-ng gives some real words an event of length 0, which
//     word_alignment ignores (a word before a closing curly quote, "1800’s"): then the word at the event's text
//     position, never one before the previous syllable's word. A group whose phonemes report another text
//     position than their event counts as unaligned.
//  5. Several text words spoken as one espeak-ng word ("there were", "no one", "U.S.A.") have one event; the
//     words after the first have none and word_alignment interpolates their timings. A syllable whose time lies
//     at or after the start of such a following word moves to it (the last one starting at or before the time).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "speech/synthesizer.h"
#include "speech/word_alignment.h"

namespace gesture::speech {

// Between the phonemes of a word in the phoneme string (espeak-ng's phonememode bits 8-23).
constexpr char kPhonemeSeparator = '_';
constexpr int kResyncWindow = 3;

struct SynthPhonemeEvent {
  int word_event = -1;    // index of the word event it follows (-1: before the first)
  int text_position = 0;  // 1-based code point index of its word, as espeak-ng reports it
  int64_t sample = 0;     // audio position of its onset, in samples from the start
  std::string name;       // IPA, at most 8 bytes (espeak-ng's limit); empty for pauses
};

struct StressAlignment {
  std::vector<StressedSyllable> syllables;  // sorted by time
  int unaligned_words = 0;                  // words of the phoneme string whose stress found no place
};

// `words` = AlignWordEvents(text, word_events, ...): the timings the syllables' words refer to.
StressAlignment AlignStress(std::string_view text, const std::vector<SynthWordEvent>& word_events,
                            const std::vector<WordTiming>& words, std::string_view phoneme_string,
                            const std::vector<SynthPhonemeEvent>& phonemes, int sample_rate);

}  // namespace gesture::speech
