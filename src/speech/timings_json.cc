#include "speech/timings_json.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"
#include "core/format.h"
#include "core/json_util.h"
#include "core/utf8.h"
#include "speech/mfa_json.h"

namespace gesture::speech {
namespace {

using nlohmann::json;

constexpr const char* kFormatName = "gesture.timings";
constexpr int kFormatVersion = 1;

double RoundMs(double ms) { return std::round(ms * 1000.0) / 1000.0; }

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Byte offsets where the elements of the words array begin (the top-level array, or the array under the
// top-level key "words"), so that errors about word i can name its line. nlohmann::json keeps no positions.
std::vector<size_t> WordElementOffsets(const std::string& s) {
  std::vector<size_t> offsets;
  std::vector<char> stack;
  bool in_string = false;
  bool escape = false;
  bool expect_element = false;
  bool words_array = false;  // the open array at the words level is the one we want
  std::string last_string;
  std::string current;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_string) {
      if (escape) {
        escape = false;
      } else if (c == '\\') {
        escape = true;
      } else if (c == '"') {
        in_string = false;
        last_string = current;
      } else {
        current += c;
      }
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    const bool at_words_level = words_array && !stack.empty() && stack.back() == '[' &&
                                (stack.size() == 1 || (stack.size() == 2 && stack[0] == '{'));
    if (expect_element && at_words_level && c != ']') offsets.push_back(i);
    expect_element = false;
    if (c == '"') {
      in_string = true;
      current.clear();
    } else if (c == '{' || c == '[') {
      if (c == '[' && (stack.empty() || (stack.size() == 1 && stack[0] == '{' && Lower(last_string) == "words"))) {
        words_array = true;
        expect_element = true;
      }
      stack.push_back(c);
    } else if (c == '}' || c == ']') {
      if (!stack.empty()) stack.pop_back();
    } else if (c == ',' && at_words_level) {
      expect_element = true;
    }
  }
  return offsets;
}

// 1-based line of each (ascending) offset, in one pass over the text.
std::vector<int> LinesOfOffsets(const std::string& s, const std::vector<size_t>& offsets) {
  std::vector<int> lines;
  lines.reserve(offsets.size());
  int line = 1;
  size_t at = 0;
  for (const size_t offset : offsets) {
    for (; at < offset && at < s.size(); ++at) line += s[at] == '\n' ? 1 : 0;
    lines.push_back(line);
  }
  return lines;
}

// The JSON path ("words[3].word", "tiers.words.entries[2][2]") of the value holding byte `at`, from a scan of the
// raw text (used before parsing, when the text is not valid UTF-8 and the parser cannot say).
std::string JsonPathAt(const std::string& s, size_t at) {
  struct Frame {
    bool array = false;
    size_t index = 0;
    std::string key;
    bool expect_key = true;
  };
  std::vector<Frame> stack;
  bool in_string = false, escape = false, reading_key = false;
  std::string current;
  for (size_t i = 0; i < at && i < s.size(); ++i) {
    const char c = s[i];
    if (in_string) {
      if (escape) {
        escape = false;
      } else if (c == '\\') {
        escape = true;
      } else if (c == '"') {
        in_string = false;
        if (reading_key) stack.back().key = current;
      } else if (reading_key) {
        current += c;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
      reading_key = !stack.empty() && !stack.back().array && stack.back().expect_key;
      current.clear();
    } else if (c == '{' || c == '[') {
      stack.push_back({.array = c == '['});
    } else if ((c == '}' || c == ']') && !stack.empty()) {
      stack.pop_back();
    } else if (c == ':' && !stack.empty()) {
      stack.back().expect_key = false;
    } else if (c == ',' && !stack.empty()) {
      if (stack.back().array) ++stack.back().index;
      stack.back().expect_key = true;
    }
  }
  std::string path;
  for (const Frame& f : stack) {
    if (f.array) path = JsonField(path, f.index);
    else if (!f.expect_key) path = JsonField(path, f.key);
    else break;  // the byte is in a key: the path is the object's
  }
  return path;
}

class WordReader {
 public:
  WordReader(const std::string& file, const std::string& bytes)
      : file_(file), lines_(LinesOfOffsets(bytes, WordElementOffsets(bytes))) {}

  [[noreturn]] void Fail(size_t index, const std::string& field, const std::string& message) const {
    throw Error("timings.json", message,
                {.file = file_, .line = Line(index), .field = Field(index) + (field.empty() ? "" : "." + field)});
  }

  int Line(size_t index) const { return index < lines_.size() ? lines_[index] : 0; }
  static std::string Field(size_t index) { return "words[" + std::to_string(index) + "]"; }

  static constexpr size_t kDocument = static_cast<size_t>(-1);

  // Case-insensitive key lookup. Two keys that differ only in case ("start" and "Start") would name one field
  // twice, as a duplicate key does: refused. `index` is the word the object is (kDocument: the top level).
  const json* Find(const json& object, const char* key, size_t index = kDocument) const {
    const std::string want = Lower(key);
    const json* found = nullptr;
    std::string found_key;
    for (auto it = object.begin(); it != object.end(); ++it) {
      if (Lower(it.key()) != want) continue;
      if (found != nullptr) {
        const std::string message = "keys \"" + found_key + "\" and \"" + it.key() +
                                    "\" name the same field (keys are matched ignoring case); give it once";
        if (index == kDocument) throw Error("timings.json", message, {.file = file_, .field = it.key()});
        Fail(index, it.key(), message);
      }
      found = &it.value();
      found_key = it.key();
    }
    return found;
  }

  // Seconds from a number or an ISO-8601 duration "PT1.5S" / "PT1M2.5S".
  double Seconds(size_t index, const char* key, const json& v) const {
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) {
      const std::string s = v.get<std::string>();
      if (s.rfind("PT", 0) == 0) {
        double total = 0.0;
        const char* p = s.c_str() + 2;
        while (*p != '\0') {
          char* end = nullptr;
          const double value = std::strtod(p, &end);
          if (end == p) break;
          if (*end == 'H') total += 3600.0 * value;
          else if (*end == 'M') total += 60.0 * value;
          else if (*end == 'S') total += value;
          else break;
          p = end + 1;
        }
        if (*p == '\0') return total;
      }
      Fail(index, key, "expected a number or an ISO-8601 duration such as \"PT1.25S\", found \"" + s + "\"");
    }
    Fail(index, key, "expected a number, found " + std::string(v.type_name()));
  }

  double Number(size_t index, const char* key, const json& v) const {
    if (!v.is_number()) Fail(index, key, "expected a number, found " + std::string(v.type_name()));
    return v.get<double>();
  }

  TimedWord Read(size_t index, const json& w) const {
    if (!w.is_object())
      Fail(index, "", "expected an object {\"word\", \"start_ms\", \"end_ms\"}, found " + std::string(w.type_name()));
    TimedWord out;
    out.line = Line(index);
    out.field = Field(index);
    const json* word = Find(w, "word", index);
    if (word == nullptr) word = Find(w, "text", index);
    if (word == nullptr) Fail(index, "word", "missing \"word\" (the word as written)");
    if (!word->is_string()) Fail(index, "word", "expected a string, found " + std::string(word->type_name()));
    out.word = word->get<std::string>();
    constexpr double kTicksPerMs = 10000.0;  // Azure: 100 ns ticks
    if (const json* s = Find(w, "start_ms", index)) {
      const json* e = Find(w, "end_ms", index);
      if (e == nullptr) Fail(index, "end_ms", "missing \"end_ms\" (given \"start_ms\")");
      out.start_ms = Number(index, "start_ms", *s);
      out.end_ms = Number(index, "end_ms", *e);
    } else if (const json* s2 = Find(w, "start", index)) {
      const json* e = Find(w, "end", index);
      if (e == nullptr) Fail(index, "end", "missing \"end\" (seconds; given \"start\")");
      out.start_ms = 1000.0 * Seconds(index, "start", *s2);
      out.end_ms = 1000.0 * Seconds(index, "end", *e);
    } else if (const json* t = Find(w, "offsetInTicks", index)) {
      const json* d = Find(w, "durationInTicks", index);
      if (d == nullptr) Fail(index, "durationInTicks", "missing \"durationInTicks\" (given \"offsetInTicks\")");
      out.start_ms = Number(index, "offsetInTicks", *t) / kTicksPerMs;
      out.end_ms = out.start_ms + Number(index, "durationInTicks", *d) / kTicksPerMs;
    } else if (const json* o = Find(w, "offset", index)) {
      const json* d = Find(w, "duration", index);
      if (d == nullptr) Fail(index, "duration", "missing \"duration\" (given \"offset\")");
      // Azure writes ticks as numbers and ISO-8601 durations as strings.
      out.start_ms = o->is_string() ? 1000.0 * Seconds(index, "offset", *o) : Number(index, "offset", *o) / kTicksPerMs;
      out.end_ms = out.start_ms + (d->is_string() ? 1000.0 * Seconds(index, "duration", *d)
                                                  : Number(index, "duration", *d) / kTicksPerMs);
    } else {
      Fail(index, "start_ms",
           "missing timing: give \"start_ms\"/\"end_ms\" (ms), \"start\"/\"end\" (s) or "
           "\"offsetInTicks\"/\"durationInTicks\" (100 ns)");
    }
    constexpr double kMaxMs = kMaxTimingSeconds * 1000.0;
    if (!std::isfinite(out.start_ms) || out.start_ms < 0.0 || out.start_ms > kMaxMs)
      Fail(index, "start_ms", "start " + FormatNumber(out.start_ms, 10) + " ms is outside [0, 86400000] ms (24 h)");
    if (!std::isfinite(out.end_ms) || out.end_ms > kMaxMs)
      Fail(index, "end_ms", "end " + FormatNumber(out.end_ms, 10) + " ms is outside [0, 86400000] ms (24 h)");
    if (out.end_ms < out.start_ms) {
      Fail(index, "end_ms",
           "word ends (" + std::to_string(out.end_ms) + " ms) before it starts (" + std::to_string(out.start_ms) +
               " ms)");
    }
    return out;
  }

 private:
  std::string file_;
  std::vector<int> lines_;  // of each word element
};

}  // namespace

std::string EncodeTimingsJson(const TimingsDocument& doc) {
  nlohmann::ordered_json words = nlohmann::ordered_json::array();
  for (const WordTiming& w : doc.words) {
    words.push_back({{"word", w.text},
                     {"start_ms", RoundMs(w.start_ms)},
                     {"end_ms", RoundMs(w.end_ms)},
                     {"char_begin", w.char_begin},
                     {"char_end", w.char_end}});
  }
  nlohmann::ordered_json out = {{"format", kFormatName},
                                {"version", kFormatVersion},
                                {"text", doc.text},
                                {"duration_ms", RoundMs(doc.duration_ms)}};
  if (!doc.source.empty()) out["source"] = doc.source;
  // One word per line keeps the file readable and diffable.
  std::string body = "{\n";
  for (auto it = out.begin(); it != out.end(); ++it)
    body += "  " + nlohmann::ordered_json(it.key()).dump() + ": " + it.value().dump() + ",\n";
  body += "  \"words\": [";
  for (size_t i = 0; i < words.size(); ++i) body += std::string(i == 0 ? "\n" : ",\n") + "    " + words[i].dump();
  body += words.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return body;
}

void WriteTimingsJson(const std::string& path, const TimingsDocument& doc) {
  WriteFileAtomic(path, EncodeTimingsJson(doc));
}

ImportedTimings ParseTimingsJson(const std::string& bytes, const std::string& file) {
  CheckTimingsFileSize(bytes.size(), file);
  if (const long bad = FirstInvalidUtf8Byte(bytes); bad >= 0) {
    const auto at = static_cast<size_t>(bad);
    const size_t line_start = bytes.rfind('\n', at == 0 ? 0 : at - 1);
    const size_t column = line_start == std::string::npos || at == 0 ? at + 1 : at - line_start;
    throw Error("timings.json", InvalidUtf8Message(bytes, at) + "; a JSON file must be UTF-8 text",
                {.file = file,
                 .line = LineOfOffset(bytes, at),
                 .column = static_cast<int>(column),
                 .field = JsonPathAt(bytes, at)});
  }
  const json root = ParseJsonText(bytes, file, "timings.json");
  if (IsMfaJson(root)) return ParseMfaJson(root, file);
  ImportedTimings out;
  out.file = file;
  const WordReader reader(file, bytes);
  const json* words = nullptr;
  if (root.is_array()) {
    words = &root;
  } else if (root.is_object()) {
    words = reader.Find(root, "words");
    if (const json* format = reader.Find(root, "format"); format != nullptr && *format != kFormatName) {
      throw Error("timings.json", "unknown format " + format->dump() + "; expected \"" + kFormatName + "\"",
                  {.file = file, .field = "format"});
    }
    if (const json* version = reader.Find(root, "version"); version != nullptr && *version != kFormatVersion) {
      throw Error("timings.json", "unsupported version " + version->dump() + "; this build reads version 1",
                  {.file = file, .field = "version"});
    }
    if (const json* t = reader.Find(root, "text")) {
      if (!t->is_string()) throw Error("timings.json", "expected a string", {.file = file, .field = "text"});
      out.text = t->get<std::string>();
    }
    if (const json* d = reader.Find(root, "duration_ms")) {
      if (!d->is_number() || !(d->get<double>() >= 0) || d->get<double>() > kMaxTimingSeconds * 1000.0) {
        throw Error("timings.json", "expected a number in [0, 86400000] (ms, 24 h), got " + d->dump(),
                    {.file = file, .field = "duration_ms"});
      }
      out.duration_ms = d->get<double>();
      out.duration_field = "duration_ms";
    }
  }
  if (words == nullptr || !words->is_array()) {
    throw Error("timings.json", "expected an array of words (top level, or under \"words\")",
                {.file = file, .line = 1, .field = "words"});
  }
  out.words_field = "words";
  CheckWordCount(words->size(), file, out.words_field);
  for (size_t i = 0; i < words->size(); ++i) {
    TimedWord w = reader.Read(i, (*words)[i]);
    if (!out.words.empty() && w.start_ms + 1e-9 < out.words.back().start_ms) {
      reader.Fail(i, "start_ms",
                  "words must be in time order (starts at " + std::to_string(w.start_ms) +
                      " ms, before the previous word's " + std::to_string(out.words.back().start_ms) + " ms)");
    }
    out.words.push_back(std::move(w));
  }
  CheckImportedTimings(out);
  return out;
}

ImportedTimings ReadTimingsJson(const std::string& path) {
  return ParseTimingsJson(ReadFile(path, kMaxTimingsFileBytes), path);
}

}  // namespace gesture::speech
