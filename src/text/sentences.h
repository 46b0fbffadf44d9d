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
// A sentence longer than max_words is cut into ceil(n / max_words) chunks of near-equal length (41 words ->
// 21 + 20), so no word is ever dropped and every word belongs to exactly one chunk, in order.
#pragma once

#include <string_view>
#include <vector>

#include "text/words.h"

namespace gesture::text {

struct SentenceParams {
  int max_words = 40;  // the paper's input cap; longer sentences are split into chunks
};

struct SentenceSpan {
  int first_word = 0;  // index into the utterance's words (SplitWords order)
  int word_count = 0;
  int char_begin = 0;  // byte span of the chunk's words in the utterance text, end exclusive
  int char_end = 0;
  int sentence_index = 0;  // which sentence of the utterance this chunk comes from (chunks share it)
};

// Chunks of at most params.max_words words covering every word of `words` exactly once, in order.
// `words` must be SplitWords(utf8). Throws Error "text.sentence_params" if max_words < 1.
std::vector<SentenceSpan> SplitSentences(std::string_view utf8, const std::vector<TextWord>& words,
                                         const SentenceParams& params = {});

}  // namespace gesture::text
