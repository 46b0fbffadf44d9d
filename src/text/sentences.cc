#include "text/sentences.h"

#include <array>
#include <cmath>
#include <string>

#include "core/error.h"

namespace gesture::text {
namespace {

bool IsTitleAbbreviation(std::string_view normalized) {
  static constexpr std::array<std::string_view, 10> kTitles = {"mr", "mrs", "ms", "dr", "prof",
                                                               "st", "jr",  "sr", "vs", "mt"};
  for (auto t : kTitles) {
    if (normalized == t) return true;
  }
  return false;
}

// Whether the separator text between two words ends a sentence.
bool EndsSentence(std::string_view gap, std::string_view previous_normalized) {
  bool terminator = false, whitespace = false;
  int newlines = 0, periods = 0;
  for (size_t i = 0; i < gap.size(); ++i) {
    const char c = gap[i];
    if (c == '.') ++periods;
    if (c == '.' || c == '!' || c == '?' || c == ';') terminator = true;
    if (gap.compare(i, 3, "\xE2\x80\xA6") == 0) terminator = true;
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') whitespace = true;
    if (c == '\n') ++newlines;
  }
  if (newlines >= 2) return true;
  if (!terminator || !whitespace) return false;
  // "Mr. Smith": a lone period after a title abbreviation.
  if (IsTitleAbbreviation(previous_normalized) && periods == 1 && gap.find_first_of("!?;") == std::string_view::npos)
    return false;
  return true;
}

}  // namespace

std::vector<SentenceSpan> SplitSentences(std::string_view utf8, const std::vector<TextWord>& words,
                                         const SentenceParams& params, std::span<const WordTiming> timings) {
  if (params.max_words < 1)
    throw Error("text.sentence_params", "max_words must be >= 1, got " + std::to_string(params.max_words),
                {.field = "max_words"});
  if (!std::isfinite(params.pause_ms))
    throw Error("text.sentence_params", "pause_ms must be a finite number of milliseconds", {.field = "pause_ms"});
  if (!timings.empty() && timings.size() != words.size())
    throw Error("text.sentence_timings", "got timings for " + std::to_string(timings.size()) + " words, the text has " +
                                             std::to_string(words.size()));
  const bool pauses = !timings.empty() && params.pause_ms > 0.0;
  std::vector<SentenceSpan> chunks;
  const int n = static_cast<int>(words.size());
  int sentence_start = 0, sentence_index = 0;
  auto emit_sentence = [&](int begin, int end) {  // words [begin, end)
    const int count = end - begin;
    const int pieces = (count + params.max_words - 1) / params.max_words;
    int first = begin;
    for (int p = 0; p < pieces; ++p) {
      // near-equal sizes: the first (count % pieces) chunks get one extra word
      const int size = count / pieces + (p < count % pieces ? 1 : 0);
      SentenceSpan span;
      span.first_word = first;
      span.word_count = size;
      span.char_begin = words[static_cast<size_t>(first)].char_begin;
      span.char_end = words[static_cast<size_t>(first + size - 1)].char_end;
      span.sentence_index = sentence_index;
      chunks.push_back(span);
      first += size;
    }
    ++sentence_index;
  };
  for (int i = 0; i < n; ++i) {
    const bool last = i + 1 == n;
    bool boundary = last;
    if (!last) {
      const auto& a = words[static_cast<size_t>(i)];
      const auto& b = words[static_cast<size_t>(i + 1)];
      const auto gap = utf8.substr(static_cast<size_t>(a.char_end), static_cast<size_t>(b.char_begin - a.char_end));
      boundary = EndsSentence(gap, a.normalized) ||
                 (pauses && timings[static_cast<size_t>(i + 1)].start_ms - timings[static_cast<size_t>(i)].end_ms >=
                                params.pause_ms);
    }
    if (boundary) {
      emit_sentence(sentence_start, i + 1);
      sentence_start = i + 1;
    }
  }
  return chunks;
}

}  // namespace gesture::text
