// Module text: gesture markup, word and sentence segmentation, word vectors and their cache, sentence encoders.
// Word segmentation shared by the predictor and the speech module, so that predictions and word timings refer
// to the same words, in the same order.
//
// Rule: a word is a maximal run of word characters, where word characters are ASCII letters and digits, every
// non-ASCII UTF-8 code point (so "café" and "naïve" stay one word), and an apostrophe (' or U+2019) or hyphen
// that has word characters on both sides ("don't", "well-known"). Everything else (spaces, punctuation,
// symbols) separates words. "3.5" is two words ("3", "5"), as espeak-ng also speaks it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace gesture::text {

struct TextWord {
  std::string text;        // exactly as written
  std::string normalized;  // lowercase, U+2019 apostrophe mapped to ', for lookups
  int char_begin = 0;      // byte offset into the UTF-8 input
  int char_end = 0;        // exclusive
};

std::vector<TextWord> SplitWords(std::string_view utf8);

// Lowercases ASCII letters and maps U+2019 to '\''.
std::string NormalizeWord(std::string_view word);

}  // namespace gesture::text
