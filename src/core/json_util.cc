#include "core/json_util.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "core/format.h"
#include "core/utf8.h"

namespace gesture {
namespace {

// 1-based line and column of a byte offset.
std::pair<int, int> LineColumn(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, static_cast<int>(offset - line_start) + 1};
}

// nlohmann's what() is "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error ...";
// the location is ours, so keep only the reason after the last ": " of its prefix.
std::string Reason(const std::string& what) {
  const size_t close = what.find("] ");
  std::string s = close == std::string::npos ? what : what.substr(close + 2);
  if (s.rfind("parse error", 0) == 0) {
    const size_t colon = s.find(": ");
    if (colon != std::string::npos) s = s.substr(colon + 2);
  }
  return s;
}

// One open object or array while scanning for duplicate keys.
struct OpenContainer {
  bool is_object = false;
  bool expecting_key = false;
  std::string key;                               // the member being read (objects)
  size_t index = 0;                              // the element being read (arrays)
  std::unordered_map<std::string, size_t> keys;  // key -> offset of its first appearance
};

std::string FieldPathOf(const std::vector<OpenContainer>& open) {
  std::string path;
  for (const OpenContainer& c : open) path = c.is_object ? JsonField(path, c.key) : JsonField(path, c.index);
  return path;
}

// `text` is valid JSON (nlohmann parsed it): one linear pass over its tokens finds the first key that appears
// twice in one object, which nlohmann would otherwise resolve silently by keeping the last.
void RefuseDuplicateKeys(const std::string& text, const std::string& file, const std::string& id) {
  std::vector<OpenContainer> open;
  size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // nlohmann skips a UTF-8 byte order mark
  while (i < text.size()) {
    const char c = text[i];
    if (c == '{' || c == '[') {
      OpenContainer container;
      container.is_object = c == '{';
      container.expecting_key = container.is_object;
      open.push_back(std::move(container));
      ++i;
    } else if (c == '}' || c == ']') {
      if (open.empty()) return;  // not reached for text nlohmann accepted; a guard, not a check
      open.pop_back();
      ++i;
    } else if (c == ',') {
      if (!open.empty()) {
        if (open.back().is_object) open.back().expecting_key = true;
        else ++open.back().index;
      }
      ++i;
    } else if (c == '"') {
      const size_t start = i++;
      bool escaped = false;
      while (i < text.size() && text[i] != '"') {
        if (text[i] == '\\') {
          escaped = true;
          ++i;
        }
        ++i;
      }
      ++i;  // the closing quote
      if (!open.empty() && open.back().is_object && open.back().expecting_key) {
        OpenContainer& object = open.back();
        const std::string raw = text.substr(start, i - start);
        // keys spelled with escapes ("\u0061" is "a") compare by what they decode to
        std::string key = escaped ? nlohmann::json::parse(raw).get<std::string>() : raw.substr(1, raw.size() - 2);
        object.expecting_key = false;
        const auto [first, inserted] = object.keys.emplace(key, start);
        object.key = key;
        if (!inserted) {
          const auto [line, column] = LineColumn(text, start);
          const auto [first_line, first_column] = LineColumn(text, first->second);
          // one-line texts (a JSON Lines record) give only the column: the caller places the line
          const std::string first_at = text.find('\n') == std::string::npos
                                           ? "column " + std::to_string(first_column)
                                           : "line " + std::to_string(first_line) + ", column " +
                                                 std::to_string(first_column);
          throw Error(id,
                      "duplicate key \"" + ShortenForMessage(key, 64) + "\" (first at " + first_at +
                          "): a key may appear only once in an object",
                      {.file = file, .line = line, .column = column, .field = FieldPathOf(open)});
        }
      }
    } else {
      ++i;
    }
  }
}

}  // namespace

nlohmann::json ParseJsonText(const std::string& text, const std::string& file, const std::string& id) {
  // nlohmann ends the input at a NUL byte, so anything after one was ignored silently; JSON text has none
  // (a NUL inside a string must be written \u0000)
  if (const size_t nul = text.find('\0'); nul != std::string::npos) {
    const auto [line, column] = LineColumn(text, nul);
    throw Error(id, "invalid JSON: a NUL byte (JSON text holds none; is the file binary, or UTF-16?)",
                {.file = file, .line = line, .column = column});
  }
  try {
    nlohmann::json doc = nlohmann::json::parse(text);
    RefuseDuplicateKeys(text, file, id);
    return doc;
  } catch (const Error&) {
    throw;
  } catch (const nlohmann::json::parse_error& e) {
    const auto [line, column] = LineColumn(text, e.byte > 0 ? e.byte - 1 : 0);
    throw Error(id, "invalid JSON: " + Reason(e.what()), {.file = file, .line = line, .column = column});
  } catch (const nlohmann::json::out_of_range& e) {
    // 406: a number literal too large for a double ("1e999"); the exception carries the literal, not its place
    const std::string what = e.what();
    const size_t open = what.find('\''), close = what.rfind('\'');
    if (e.id == 406 && open != std::string::npos && close > open) {
      const std::string literal = what.substr(open + 1, close - open - 1);
      const size_t at = text.find(literal);
      const auto [line, column] = LineColumn(text, at == std::string::npos ? 0 : at);
      throw Error(
          id, "number " + literal + " is out of range (it does not fit a double)",
          {.file = file, .line = at == std::string::npos ? 0 : line, .column = at == std::string::npos ? 0 : column});
    }
    throw Error(id, "invalid JSON: " + Reason(what), {.file = file});
  } catch (const nlohmann::json::exception& e) {
    throw Error(id, "invalid JSON: " + Reason(e.what()), {.file = file});
  }
}

nlohmann::json ParseJsonLine(const std::string& line_text, const std::string& file, int line_number,
                             const std::string& id) {
  try {
    return ParseJsonText(line_text, file, id);
  } catch (const Error& e) {
    Location where = e.where();
    where.line = line_number;
    throw Error(e.id(), e.message(), where);
  }
}

std::string JsonField(const std::string& path, size_t index) { return path + "[" + std::to_string(index) + "]"; }

std::string JsonField(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

int JsonInt(const nlohmann::json& value, int min, int max, const std::string& id, const Location& where) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!value.is_number_integer()) {
    throw Error(id,
                "expected an integer in " + range + ", got " +
                    (value.is_number() ? FormatNumber(value.get<double>()) : std::string(value.type_name())),
                where);
  }
  // unsigned values above INT64_MAX and signed ones outside [min, max] are refused before any narrowing
  const bool too_big = value.is_number_unsigned() ? value.get<uint64_t>() > static_cast<uint64_t>(max)
                                                  : value.get<int64_t>() > max;
  // nlohmann stores every non-negative integer as unsigned: 0 must still meet a positive minimum
  const bool too_small = value.is_number_unsigned() ? min > 0 && value.get<uint64_t>() < static_cast<uint64_t>(min)
                                                    : value.get<int64_t>() < min;
  if (too_big || too_small) {
    const std::string shown = value.is_number_unsigned() ? std::to_string(value.get<uint64_t>())
                                                         : std::to_string(value.get<int64_t>());
    throw Error(id, "expected an integer in " + range + ", got " + shown, where);
  }
  return static_cast<int>(value.get<int64_t>());
}

double JsonNumber(const nlohmann::json& value, double min, double max, const std::string& id, const Location& where) {
  const std::string range = "[" + FormatNumber(min) + ", " + FormatNumber(max) + "]";
  if (!value.is_number()) throw Error(id, "expected a number in " + range + ", got " + value.type_name(), where);
  const double v = value.get<double>();
  if (!std::isfinite(v) || v < min || v > max)
    throw Error(id, "expected a number in " + range + ", got " + FormatNumber(v), where);
  return v;
}

}  // namespace gesture
