// Sentence splitting and the paper's 40-word cap, on top of SplitWords.
//
// Usage:
//   auto words = gesture::text::SplitWords(text);
//   for (const auto& chunk : gesture::text::SplitSentences(text, words)) {
//     // words[chunk.first_word .. chunk.first_word + chunk.word_count) form one model input (<= 40 words);
//     // text.substr(chunk.char_begin, chunk.char_end - chunk.char_begin) is its text.
//   }
//
// Rules: a sentence ends after a word when the text between that word and the next contains '.', '!', '?', ';'
// or U+2026 (ellipsis) together with whitespace ("3.5" and "e.g." do not end a sentence), or a blank line; a
// word from a short list of title abbreviations ("Mr.", "Dr.", ...) followed by a single '.' does not end one.
// With word timings (speech, imported timings, BEAT2 training data), a pause of at least pause_ms between one
// word's end and the next word's start also ends a sentence: training and inference segment the same way
// (docs/predictor.md, "Sentences"), whether or not the text has punctuation.
// A sentence longer than max_words is cut into ceil(n / max_words) chunks of near-equal length (41 words ->
// 21 + 20), so no word is ever dropped and every word belongs to exactly one chunk, in order.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "core/types.h"
#include "text/words.h"

namespace gesture::text {

struct SentenceParams {
  int max_words = 40;       // the paper's input cap; longer sentences are split into chunks
  double pause_ms = 200.0;  // with word timings: a gap this long ends a sentence (<= 0: pauses ignored)
};

struct SentenceSpan {
  int first_word = 0;  // index into the utterance's words (SplitWords order)
  int word_count = 0;
  int char_begin = 0;  // byte span of the chunk's words in the utterance text, end exclusive
  int char_end = 0;
  int sentence_index = 0;  // which sentence of the utterance this chunk comes from (chunks share it)
};

// Chunks of at most params.max_words words covering every word of `words` exactly once, in order.
// `words` must be SplitWords(utf8); `timings`, when not empty, one per word in the same order (only start_ms and
// end_ms are read). Throws Error "text.sentence_params" if max_words < 1 or pause_ms is not finite, and
// "text.sentence_timings" if timings are given for a different number of words.
std::vector<SentenceSpan> SplitSentences(std::string_view utf8, const std::vector<TextWord>& words,
                                         const SentenceParams& params = {}, std::span<const WordTiming> timings = {});

}  // namespace gesture::text
