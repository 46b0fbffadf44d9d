#include "speech/timings.h"

#include "core/error.h"
#include "core/file_util.h"
#include "core/format.h"
#include "core/utf8.h"
#include "speech/textgrid.h"
#include "speech/timings_json.h"
#include "text/words.h"

namespace gesture::speech {
namespace {

int CodePoints(const std::string& s) {
  int n = 0;
  for (char c : s) n += (static_cast<unsigned char>(c) & 0xC0) == 0x80 ? 0 : 1;
  return n;
}

// An imported word split into text words, with its share of the interval.
struct Piece {
  std::string word;
  double start_ms = 0.0;
  double end_ms = 0.0;
  int line = 0;
  size_t source_index = 0;
};

std::vector<Piece> SplitImported(const std::vector<TimedWord>& words) {
  std::vector<Piece> pieces;
  for (size_t i = 0; i < words.size(); ++i) {
    const TimedWord& w = words[i];
    const auto parts = text::SplitWords(w.word);
    double total = 0.0;
    for (const auto& p : parts) total += CodePoints(p.text);
    double t = w.start_ms;
    for (const auto& p : parts) {
      const double share = (w.end_ms - w.start_ms) * CodePoints(p.text) / total;
      pieces.push_back({.word = p.text, .start_ms = t, .end_ms = t + share, .line = w.line, .source_index = i});
      t += share;
    }
  }
  return pieces;
}

std::string Ms(double ms) { return FormatNumber(ms, 10) + " ms"; }

Location WordLocation(const ImportedTimings& t, const TimedWord& w) {
  return {.file = t.file, .line = w.line, .field = w.field};
}

}  // namespace

void CheckTimingsFileSize(size_t bytes, const std::string& file) {
  if (bytes > kMaxTimingsFileBytes) {
    throw Error("timings.limit",
                "the file is " + std::to_string(bytes) + " bytes; timings files of at most " +
                    std::to_string(kMaxTimingsFileBytes) + " bytes (64 MiB) are read",
                {.file = file});
  }
}

void CheckWordsEndBy(const ImportedTimings& t, double end_ms, const std::string& end_field) {
  for (const TimedWord& w : t.words) {
    if (w.end_ms > end_ms + kTimingToleranceMs) {
      throw Error("timings.duration",
                  "word '" + ShortenForMessage(w.word, kMessageWordBytes) + "' ends at " + Ms(w.end_ms) +
                      ", after the recording's end (" + end_field + " = " + Ms(end_ms) +
                      "); every word must end within the recording (tolerance " + Ms(kTimingToleranceMs) + ")",
                  WordLocation(t, w));
    }
  }
}

void CheckWordCount(size_t count, const std::string& file, const std::string& field) {
  if (count > kMaxWords) {
    throw Error("timings.limit",
                "the file has " + std::to_string(count) + " words; at most " + std::to_string(kMaxWords) +
                    " words are read from one timings file (split the recording into several)",
                {.file = file, .field = field});
  }
}

void CheckImportedTimings(const ImportedTimings& t) {
  CheckWordCount(t.words.size(), t.file, t.words_field);
  size_t spoken = 0;
  for (size_t i = 0; i < t.words.size(); ++i) {
    const TimedWord& w = t.words[i];
    if (w.word.size() > kMaxWordBytes) {
      throw Error("timings.limit",
                  "word '" + ShortenForMessage(w.word, kMessageWordBytes) + "' is " + std::to_string(w.word.size()) +
                      " bytes long; at most " + std::to_string(kMaxWordBytes) + " bytes per word are read",
                  WordLocation(t, w));
    }
    if (i > 0 && w.start_ms + kTimingToleranceMs < t.words[i - 1].end_ms) {
      const TimedWord& previous = t.words[i - 1];
      throw Error("timings.overlap",
                  "word '" + ShortenForMessage(w.word, kMessageWordBytes) + "' starts at " + Ms(w.start_ms) +
                      ", before the previous word '" + ShortenForMessage(previous.word, kMessageWordBytes) + "'" +
                      (previous.field.empty() ? std::string() : " (" + previous.field + ")") + " ends at " +
                      Ms(previous.end_ms) + "; words must not overlap (tolerance " + Ms(kTimingToleranceMs) + ")",
                  WordLocation(t, w));
    }
    if (!text::SplitWords(w.word).empty()) ++spoken;
  }
  if (!t.duration_field.empty()) CheckWordsEndBy(t, t.duration_ms, t.duration_field);
  if (spoken == 0) {
    throw Error("timings.no_words",
                "the file has no words " +
                    std::string(t.words.empty() ? "(none, or only silences and empty labels)"
                                                : "(its labels have no letters or digits)") +
                    "; there is nothing to time gestures to",
                {.file = t.file, .field = t.words_field});
  }
}

std::string ComparableWord(const std::string& word) {
  std::string out;
  for (char c : text::NormalizeWord(word)) {
    if (c != '\'' && c != '-') out += c;
  }
  return out;
}

ImportedTimings ReadTimingsFile(const std::string& path) {
  return ParseTimingsFile(ReadFile(path, kMaxTimingsFileBytes), path);
}

ImportedTimings ParseTimingsFile(const std::string& bytes, const std::string& path) {
  CheckTimingsFileSize(bytes.size(), path);
  if (LooksLikeTextGrid(bytes)) return ParseTextGrid(bytes, path);
  const size_t first = bytes.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (first != std::string::npos && (bytes[first] == '{' || bytes[first] == '[')) return ParseTimingsJson(bytes, path);
  throw Error("timings.format",
              "neither a Praat TextGrid (starting with 'File type = \"ooTextFile\"') nor JSON timings "
              "(an object or array); see docs/timings-format.md",
              {.file = path, .line = 1});
}

TimedText ResolveTimings(const ImportedTimings& imported, const std::string& text) {
  for (const TimedWord& w : imported.words) {
    if (!(w.end_ms > w.start_ms) && !text::SplitWords(w.word).empty()) {
      throw Error("timings.word_duration",
                  "word '" + w.word + "' has no duration (it starts and ends at " + FormatNumber(w.start_ms, 10) +
                      " ms); every word needs end > start",
                  {.file = imported.file, .line = w.line});
    }
  }
  const std::vector<Piece> pieces = SplitImported(imported.words);
  TimedText out;
  out.text = !text.empty() ? text : imported.text;
  if (out.text.empty()) {
    for (const Piece& p : pieces) out.text += (out.text.empty() ? "" : " ") + p.word;
  }
  const auto words = text::SplitWords(out.text);
  const std::string text_origin = !text.empty() ? "the text" : "the file's \"text\"";
  const size_t common = std::min(words.size(), pieces.size());
  for (size_t i = 0; i < common; ++i) {
    if (ComparableWord(words[i].text) != ComparableWord(pieces[i].word)) {
      throw Error("timings.mismatch",
                  "word " + std::to_string(i) + " of the timings is '" + pieces[i].word + "' but word " +
                      std::to_string(i) + " of " + text_origin + " is '" + words[i].text +
                      "' (words are compared ignoring case, apostrophes and hyphens)",
                  {.file = imported.file, .line = pieces[i].line});
    }
  }
  if (words.size() != pieces.size()) {
    const bool text_longer = words.size() > pieces.size();
    const std::string first_extra = text_longer ? "'" + words[common].text + "' of " + text_origin
                                                : "'" + pieces[common].word + "' of the timings";
    throw Error("timings.mismatch",
                "the timings have " + std::to_string(pieces.size()) + " words but " + text_origin + " has " +
                    std::to_string(words.size()) + "; the first unmatched is word " + std::to_string(common) + " " +
                    first_extra,
                {.file = imported.file, .line = text_longer || pieces.empty() ? 0 : pieces[common].line});
  }
  out.words.reserve(words.size());
  for (size_t i = 0; i < words.size(); ++i) {
    out.words.push_back({.text = words[i].text,
                         .char_begin = words[i].char_begin,
                         .char_end = words[i].char_end,
                         .start_ms = pieces[i].start_ms,
                         .end_ms = pieces[i].end_ms});
  }
  const double last_end_ms = out.words.empty() ? 0.0 : out.words.back().end_ms;
  if (imported.duration_ms > last_end_ms + kMaxTrailingSilenceMs) {
    throw Error("timings.duration",
                "the file's duration (" + FormatNumber(imported.duration_ms, 10) + " ms) runs " +
                    FormatNumber(imported.duration_ms - last_end_ms, 10) + " ms past its last word (ending at " +
                    FormatNumber(last_end_ms, 10) + " ms); at most " + FormatNumber(kMaxTrailingSilenceMs, 10) +
                    " ms of trailing silence are rendered",
                {.file = imported.file, .field = imported.duration_field});
  }
  out.duration_ms = imported.duration_ms > 0.0 ? imported.duration_ms : last_end_ms;
  return out;
}

}  // namespace gesture::speech
