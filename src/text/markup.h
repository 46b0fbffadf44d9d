// Author overrides written into the text as SSML-style marks: force a gesture on a word (optionally naming a
// clip or a bin), suppress one, or move the stroke of one word to its own lead. Grammar: docs/markup.md.
//
// Usage:
//   gesture::text::MarkedText m = gesture::text::ParseMarkup(
//       "The <mark name=\"gesture:force clip=joy_high\"/>huge wave <mark name=\"gesture:none\"/>crashed.");
//   m.text;       // "The huge wave crashed." -- what is spoken, predicted and written to words.json
//   m.overrides;  // {word 1 "huge": force, clip joy_high}, {word 3 "crashed": none}
//   // word_index counts the words of text::SplitWords(m.text), the words of words.json and prediction.json.
//
// A mark applies to the word that follows it and produces no word and no sound: marks are removed before
// synthesis, so the plain text and the marked-up text give byte-identical speech and word timings.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "report/bands.h"

namespace gesture::text {

// The per-word lead a mark may set: the tight band (report/bands.h), in whole ms.
inline constexpr int kMarkupLeadMinMs = static_cast<int>(report::kTightBandMinMs);
inline constexpr int kMarkupLeadMaxMs = static_cast<int>(report::kTightBandMaxMs);

enum class GestureAction {
  kPredicted,  // the predictor decides (a mark that only sets lead=)
  kForce,      // a gesture is placed on the word
  kNone,       // no gesture on the word
};

// "predicted", "force", "none".
const char* GestureActionName(GestureAction action);

struct WordOverride {
  int word_index = 0;  // into text::SplitWords(MarkedText::text)
  std::string word;    // that word as written
  GestureAction action = GestureAction::kPredicted;
  std::string clip;            // force only: this clip of the library ("" = chosen from the bin)
  std::string bin;             // force only: this intensity bin of the library ("" = from the intensity)
  std::optional<int> lead_ms;  // planned stroke - word onset for this word, in [-160, 0]
  // Where the (first) mark for this word starts in the marked-up text, for later errors (an unknown clip).
  std::string source;  // MarkupParams::source
  int line = 0;        // 1-based
  int column = 0;      // 1-based, in code points
};

struct MarkedText {
  std::string text;                     // the text with every mark removed (nothing else changes)
  std::vector<WordOverride> overrides;  // at most one per word, by ascending word_index
};

struct MarkupParams {
  std::string source = "text";  // names the text in errors, as Location::file (the CLI's flag, "manifest.jsonl:3")
};

// Parses the marks of a UTF-8 text (docs/markup.md). Text without "<mark" comes back unchanged with no
// overrides. Errors (each naming source:line:column of the problem and what was expected):
//   "markup.syntax"   a "<mark" that is not <mark name="..."/> (or name='...'),
//   "markup.name"     a mark name that does not start with "gesture:",
//   "markup.key"      an unknown key in a gesture mark (known: force, none, clip=, bin=, lead=),
//   "markup.value"    a bad value (empty or odd clip/bin name, lead not an integer or outside [-160, 0]),
//   "markup.conflict" contradicting or repeated keys for one word (force and none, two leads, clip without force),
//   "markup.position" a mark inside a word ("hu<mark .../>ge") or with no word after it.
MarkedText ParseMarkup(std::string_view utf8, const MarkupParams& params = {});

// 1-based line and code-point column of a byte offset into a UTF-8 text.
struct TextPosition {
  int line = 1;
  int column = 1;
};
TextPosition PositionOf(std::string_view utf8, size_t byte_offset);

}  // namespace gesture::text
