// Maps a synthesizer's word events onto the words of the text (text::SplitWords), giving every word a timing.
// Pure function of its inputs, so it is tested without running a synthesizer.
//
// Usage:
//   std::vector<WordTiming> words = AlignWordEvents(text, events, samples, 22050);
//
// Rules (docs/speech.md explains them with examples):
//  1. Position -> word. espeak-ng reports a word event's text position as a 1-based index of Unicode code points
//     (not bytes: "naïve" after "Café " is at 6); it is converted to a byte offset. An event inside a word belongs
//     to it. An event on a separator belongs to the previous word when nothing but punctuation lies between them
//     ("3.5" -> "three point five": "point" stays with "3"), else to the next word ("$5", an opening quote). Word
//     indices never go backwards (events arrive in speaking order). Events of length 0 are ignored.
//  2. Several events on one word (numbers: "42" -> "forty two", abbreviations) followed by words without events:
//     the extra events are handed, in order, to those words (espeak-ng reports "3.5"'s "five" at the '.').
//  3. Words still without an event are interpolated: the time between the previous word's onset and the next
//     word's onset is shared by the previous word and the eventless words in proportion to their code-point
//     lengths (before the first event: from the first voiced sample; after the last: to the last voiced sample).
//  4. start_ms = the word's first event; starts are made strictly increasing (a tie moves 1 ms later).
//  5. end_ms = the next word's start (the audio's end for the last word), unless a pause lies before it: then the
//     end of the last voiced frame before the pause, so pauses after a word (commas, sentence ends) are not part
//     of it. A pause is a run of >= 30 ms of unvoiced 5 ms frames (peak < max(64, 2% of the utterance's peak)),
//     ignoring up to 20 ms of voicing just before the next word's start (its sound starts slightly before its
//     event).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "core/types.h"

namespace gesture::speech {

struct SynthWordEvent {
  int text_position = 0;  // 1-based code point index into the text, as espeak-ng reports it
  int length = 0;         // in code points (espeak-ng's value; not reliable for numbers)
  int64_t sample = 0;     // audio position in samples from the start
};

struct VoicingParams {
  double frame_ms = 5.0;
  double relative_threshold = 0.02;  // of the utterance's peak |sample|
  int min_threshold = 64;
  double min_pause_ms = 30.0;    // shorter silences (stop closures) stay inside the word
  double onset_slack_ms = 20.0;  // voicing this close before the next word's start belongs to that word
};

// Rules 1 and 2 alone: the index of the text word each event times, -1 for the events rule 1 ignores (length
// 0). Size = events.size(). Stressed syllables take their word from here (stress_alignment.h).
std::vector<int> AssignWordEvents(std::string_view text, const std::vector<SynthWordEvent>& events);

// Rule 1's position -> word mapping alone, for every event (length 0 included; no ordering applied).
std::vector<int> WordsAtEventPositions(std::string_view text, const std::vector<SynthWordEvent>& events);

std::vector<WordTiming> AlignWordEvents(std::string_view text, const std::vector<SynthWordEvent>& events,
                                        const std::vector<int16_t>& samples, int sample_rate,
                                        const VoicingParams& voicing = {});

// Byte offset of each code point of valid UTF-8 text, plus text.size() at the end (size = code points + 1).
std::vector<size_t> CodePointByteOffsets(std::string_view utf8);

}  // namespace gesture::speech
