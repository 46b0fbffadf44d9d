#include "core/json_util.h"

#include <algorithm>
#include <cmath>

#include "core/format.h"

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

}  // namespace

nlohmann::json ParseJsonText(const std::string& text, const std::string& file, const std::string& id) {
  try {
    return nlohmann::json::parse(text);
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
