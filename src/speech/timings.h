// Word timings a user already has (Praat TextGrid, JSON), and mapping them onto the words of a text.
//
// Usage:
//   gesture::speech::ImportedTimings imported = gesture::speech::ReadTimingsFile("take1.TextGrid");  // or .json
//   gesture::speech::TimedText timed = gesture::speech::ResolveTimings(imported, "So when I was young...");
//   // timed.words[i] is text::SplitWords(timed.text)[i] with its start/end in ms.
//
// Formats: docs/timings-format.md (JSON, written by `gesture speak`) and docs/speech.md (TextGrid reading rules).
#pragma once

#include <string>
#include <vector>

#include "core/types.h"
#include "speech/limits.h"

namespace gesture::speech {

// Every time read from a timings file (TextGrid, JSON, MFA JSON) is finite and within [0, kMaxTimingSeconds]
// (24 hours); readers reject anything else where they parse it, naming file, line and field.
inline constexpr double kMaxTimingSeconds = 86400.0;
// A file's duration (TextGrid xmax, JSON duration_ms, MFA end) may run at most this far past its last word:
// the render's length (silent track, frames) follows the duration, so a file that claims hours after two words
// is refused instead of being rendered (Error "timings.duration").
inline constexpr double kMaxTrailingSilenceMs = 60000.0;

// One timed word as found in a file.
struct TimedWord {
  std::string word;
  double start_ms = 0.0;
  double end_ms = 0.0;
  int line = 0;       // 1-based line in the file where the word is given (0 = unknown), for error messages
  std::string field;  // where in the file ("item[1].intervals[3]", "words[2]", "tiers.words.entries[4]")
};

struct ImportedTimings {
  std::string file;              // as given, for error messages
  std::string text;              // the utterance text when the file carries one (JSON "text"), else empty
  std::vector<TimedWord> words;  // silences already dropped, in file order
  double duration_ms = 0.0;      // the recording's length when the file says (TextGrid xmax, JSON duration_ms)
  std::string duration_field;    // where the file says it ("xmax", "duration_ms", "end"), for errors
  std::string words_field;       // where the words are ("item[1].intervals", "words", "tiers.words.entries")
};

// The checks every reader applies to the words it read, so that all formats refuse the same input (Errors):
//  - "timings.limit": more than kMaxWords words, or a word longer than kMaxWordBytes bytes;
//  - "timings.overlap": a word starting more than kTimingToleranceMs before the previous word ends;
//  - "timings.duration": a word ending more than kTimingToleranceMs after the file's declared end (when the file
//    declares one: duration_field is set);
//  - "timings.no_words": no word with word characters (only silences, empty or punctuation labels).
// Each names the file, the word's line and field, the words and the times.
void CheckImportedTimings(const ImportedTimings& timings);
// The end check alone, against another declared end (a TextGrid tier's xmax) named `end_field`.
void CheckWordsEndBy(const ImportedTimings& timings, double end_ms, const std::string& end_field);
// Error "timings.limit" for more than kMaxWords words (`field`: where the words are), before they are read.
void CheckWordCount(size_t count, const std::string& file, const std::string& field);
// Error "timings.limit" for a file of more than kMaxTimingsFileBytes bytes.
void CheckTimingsFileSize(size_t bytes, const std::string& file);

// Reads a TextGrid (by content: starts with Praat's "File type" header, any supported encoding) or JSON timings
// (anything else). Throws Error "timings.format" for neither.
ImportedTimings ReadTimingsFile(const std::string& path);
// The same for a file's bytes already in memory (tests, fuzzing); `path` only names it in errors.
ImportedTimings ParseTimingsFile(const std::string& bytes, const std::string& path);

// A text with one timing per text::SplitWords word.
struct TimedText {
  std::string text;
  std::vector<WordTiming> words;
  double duration_ms = 0.0;  // imported duration, or the last word's end when the file gives none
};

// Maps the imported words onto the words of `text` (or of imported.text when `text` is empty; when both are
// empty the text is the imported words joined by single spaces). An imported word that splits into several text
// words ("3.5") shares its interval among them by code-point length; one without word characters is dropped.
// Words are compared case-, apostrophe- and hyphen-insensitively. Throws Error "timings.mismatch" naming the
// first differing word index, both words and the file line of the imported word.
TimedText ResolveTimings(const ImportedTimings& imported, const std::string& text = "");

// Lowercase, U+2019 -> ', then apostrophes and hyphens removed: the form ResolveTimings compares.
std::string ComparableWord(const std::string& word);

}  // namespace gesture::speech
