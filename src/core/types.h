// Small value types that cross module boundaries: text -> predictor -> schedule <- speech.
#pragma once

#include <string>
#include <vector>

namespace gesture {

// One word of an utterance with its timing in the audio (speech module output, schedule input).
// char_begin/char_end are byte offsets into the UTF-8 utterance text, end exclusive, as produced by
// text::SplitWords, so timings map back to the words of the text.
struct WordTiming {
  std::string text;  // the word as written in the utterance ("Don't", "42")
  int char_begin = 0;
  int char_end = 0;
  double start_ms = 0.0;  // onset in the audio
  double end_ms = 0.0;
};

// The predictor's answer for one word (predictor output, schedule input).
struct WordPrediction {
  std::string word;
  int word_index = 0;                  // index into the utterance's words
  double placement_probability = 0.0;  // P(iconic gesture on this word), 0..1
  bool placement = false;              // placement_probability >= the model's threshold
  double intensity = 0.0;              // predicted gesture intensity, 0..1
};

// A moment of the speech where a rhythmic beat can land (beats module output, schedule input).
struct BeatEvent {
  double time_ms = 0.0;   // from the start of the audio
  double strength = 0.0;  // 0..1: how strongly the speech marks it
  std::string source;     // "onset" (audio onset), "stress" (a stressed syllable), "word" (a word onset)
  int word_index = -1;    // the word it falls in; -1 in a pause
};

}  // namespace gesture
