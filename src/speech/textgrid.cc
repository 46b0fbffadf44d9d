#include "speech/textgrid.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>

#include "core/error.h"
#include "core/file_util.h"
#include "core/format.h"
#include "core/utf8.h"
#include "speech/limits.h"
#include "text/words.h"

namespace gesture::speech {
namespace {

void AppendUtf8(std::string& out, uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

std::string DecodeUtf16(const std::string& b, size_t start, bool big_endian, const std::string& file) {
  std::string out;
  out.reserve(b.size() / 2);
  int line = 1;
  auto unit = [&](size_t at) -> uint32_t {
    const auto hi = static_cast<unsigned char>(b[at + (big_endian ? 0 : 1)]);
    const auto lo = static_cast<unsigned char>(b[at + (big_endian ? 1 : 0)]);
    return (static_cast<uint32_t>(hi) << 8) | lo;
  };
  for (size_t i = start; i + 1 < b.size(); i += 2) {
    uint32_t cp = unit(i);
    if (cp >= 0xD800 && cp <= 0xDBFF) {
      if (i + 3 >= b.size() || unit(i + 2) < 0xDC00 || unit(i + 2) > 0xDFFF) {
        throw Error("textgrid.encoding", "invalid UTF-16 surrogate pair", {.file = file, .line = line});
      }
      cp = 0x10000 + ((cp - 0xD800) << 10) + (unit(i + 2) - 0xDC00);
      i += 2;
    } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
      throw Error("textgrid.encoding", "invalid UTF-16 (lone low surrogate)", {.file = file, .line = line});
    }
    if (cp == '\n') ++line;
    AppendUtf8(out, cp);
  }
  return out;
}

enum class TokenKind { kNumber, kString, kFlag, kEnd };

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string text;  // string contents (unescaped), flag name, or the number as written
  double number = 0.0;
  int line = 0;
  long invalid_utf8 = -1;  // strings: offset in the decoded text of the first invalid UTF-8 byte inside, or -1
  int invalid_line = 0;    // and its line
};

const char* KindName(TokenKind kind) {
  switch (kind) {
    case TokenKind::kNumber: return "a number";
    case TokenKind::kString: return "a quoted string";
    case TokenKind::kFlag: return "a <flag>";
    case TokenKind::kEnd: return "the end of the file";
  }
  return "?";
}

// Praat's text format is a sequence of numbers, quoted strings and <flags>; the long form adds labels
// ("xmin =", "item [1]:") that readers skip. So one tokenizer serves both forms.
class Tokenizer {
 public:
  Tokenizer(const std::string& text, std::string file) : s_(text), file_(std::move(file)) {}

  Token Next() {
    for (;;) {
      if (i_ >= s_.size()) return {.kind = TokenKind::kEnd, .line = line_};
      const char c = s_[i_];
      if (c == '\n' || (c == '\r' && (i_ + 1 >= s_.size() || s_[i_ + 1] != '\n'))) {  // LF, CRLF or CR alone
        ++line_;
        ++i_;
      } else if (c == '!') {  // comment to the end of the line
        while (i_ < s_.size() && s_[i_] != '\n' && s_[i_] != '\r') ++i_;
      } else if (c == '"') {
        return ReadString();
      } else if (c == '<') {
        const int line = line_;
        const size_t close = s_.find('>', i_);
        if (close == std::string::npos) Fail(line, "unterminated <flag>");
        Token t{.kind = TokenKind::kFlag, .text = s_.substr(i_ + 1, close - i_ - 1), .line = line};
        i_ = close + 1;
        return t;
      } else if (c == '[') {  // long-form index "[1]"
        while (i_ < s_.size() && s_[i_] != ']') {
          if (s_[i_] == '\n') ++line_;
          ++i_;
        }
        ++i_;
      } else if (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.') {
        return ReadNumber();
      } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) ++i_;
      } else {
        ++i_;  // whitespace, '=', ':', '?', and anything else outside values
      }
    }
  }

  [[noreturn]] void Fail(int line, const std::string& message) const {
    throw Error("textgrid.syntax", message, {.file = file_, .line = line});
  }

 private:
  Token ReadString() {
    Token t{.kind = TokenKind::kString, .line = line_};
    ++i_;
    const size_t begin = i_;
    for (;;) {
      if (i_ >= s_.size()) Fail(t.line, "unterminated string (a '\"' opened here is never closed)");
      const char c = s_[i_++];
      if (c == '"') {
        if (i_ < s_.size() && s_[i_] == '"') {  // "" is an escaped quote
          t.text += '"';
          ++i_;
          continue;
        }
        const long bad = FirstInvalidUtf8Byte(std::string_view(s_).substr(begin, i_ - 1 - begin));
        if (bad >= 0) {
          t.invalid_utf8 = static_cast<long>(begin) + bad;
          t.invalid_line = t.line + static_cast<int>(std::count(s_.begin() + static_cast<std::ptrdiff_t>(begin),
                                                                s_.begin() + t.invalid_utf8, '\n'));
        }
        return t;
      }
      if (c == '\n') ++line_;
      t.text += c;
    }
  }

  Token ReadNumber() {
    Token t{.kind = TokenKind::kNumber, .line = line_};
    const size_t begin = i_;
    while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.' || s_[i_] == 'e' ||
                              s_[i_] == 'E' || s_[i_] == '-' || s_[i_] == '+')) {
      ++i_;
    }
    t.text = s_.substr(begin, i_ - begin);
    char* end = nullptr;
    t.number = std::strtod(t.text.c_str(), &end);
    if (end != t.text.c_str() + t.text.size()) Fail(t.line, "malformed number '" + t.text + "'");
    return t;
  }

  const std::string& s_;
  std::string file_;
  size_t i_ = 0;
  int line_ = 1;
};

struct Interval {
  double xmin = 0.0;
  double xmax = 0.0;
  std::string text;
  int line = 0;
};

struct Tier {
  std::string tier_class;
  std::string name;
  int line = 0;
  int index = 0;  // 1-based, as in item[index]
  double xmax = 0.0;
  std::vector<Interval> intervals;  // points have xmin == xmax
};

struct Grid {
  double xmin = 0.0;
  double xmax = 0.0;
  std::vector<Tier> tiers;
};

// `line` 0: counted here (once, so the cost stays linear).
[[noreturn]] void ThrowInvalidUtf8(const std::string& text, size_t at, size_t first_byte, const std::string& file,
                                   int line = 0, const std::string& field = "") {
  throw Error("textgrid.encoding",
              InvalidUtf8Message(text, at, first_byte) +
                  "; a TextGrid must be UTF-8 or UTF-16 text (save it from Praat, or convert it with iconv)",
              {.file = file, .line = line > 0 ? line : LineOfOffset(text, at), .field = field});
}

class Parser {
 public:
  // `first_byte`: where `text` starts in the file (after a byte-order mark), for the byte named in UTF-8 errors.
  Parser(const std::string& text, const std::string& file, size_t first_byte, long first_invalid)
      : tokens_(text, file), text_(text), file_(file), first_byte_(first_byte), first_invalid_(first_invalid) {}

  Grid Parse() {
    const Token type = Expect(TokenKind::kString, "the file type (\"ooTextFile\")");
    CheckUtf8(type, "File type");
    if (type.text != "ooTextFile" && type.text != "ooTextFile short") {
      tokens_.Fail(type.line, "file type is \"" + type.text + "\"; expected \"ooTextFile\" (a Praat text file)");
    }
    const Token object = Expect(TokenKind::kString, "the object class (\"TextGrid\")");
    CheckUtf8(object, "Object class");
    if (object.text != "TextGrid") {
      tokens_.Fail(object.line, "object class is \"" + object.text + "\"; expected \"TextGrid\"");
    }
    Grid grid;
    grid.xmin = Time("xmin of the TextGrid", "xmin");
    grid.xmax = Time("xmax of the TextGrid", "xmax");
    const Token tiers = Expect(TokenKind::kFlag, "<exists> or <absent> (tiers?)");
    if (tiers.text == "absent") return grid;
    if (tiers.text != "exists") tokens_.Fail(tiers.line, "expected <exists> or <absent>, found <" + tiers.text + ">");
    const int count = Count("number of tiers (size)");
    for (int t = 0; t < count; ++t) grid.tiers.push_back(ParseTier(t + 1));
    return grid;
  }

 private:
  Tier ParseTier(int index) {
    const std::string where = "tier " + std::to_string(index);
    Tier tier;
    tier.index = index;
    const std::string tier_field = "item[" + std::to_string(index) + "].";
    const Token cls = Expect(TokenKind::kString, "the class of " + where + " (\"IntervalTier\" or \"TextTier\")");
    CheckUtf8(cls, tier_field + "class");
    tier.tier_class = cls.text;
    tier.line = cls.line;
    if (cls.text != "IntervalTier" && cls.text != "TextTier") {
      tokens_.Fail(cls.line, where + " has class \"" + cls.text + "\"; expected \"IntervalTier\" or \"TextTier\"");
    }
    const Token name = Expect(TokenKind::kString, "the name of " + where);
    CheckUtf8(name, tier_field + "name");
    tier.name = name.text;
    const std::string named = where + " (\"" + tier.name + "\")";
    Time("xmin of " + named, tier_field + "xmin");
    tier.xmax = Time("xmax of " + named, tier_field + "xmax");
    const int count =
        Count("number of " + std::string(cls.text == "IntervalTier" ? "intervals" : "points") + " of " + named);
    for (int i = 0; i < count; ++i) {
      const std::string item = (cls.text == "IntervalTier" ? "interval " : "point ") + std::to_string(i + 1) + " of " +
                               named;
      Interval interval;
      const std::string item_field = tier_field + (cls.text == "IntervalTier" ? "intervals[" : "points[") +
                                     std::to_string(i + 1) + "].";
      const Token first = Expect(TokenKind::kNumber, (cls.text == "IntervalTier" ? "xmin of " : "time of ") + item);
      CheckTime(first, (cls.text == "IntervalTier" ? "xmin of " : "time of ") + item,
                item_field + (cls.text == "IntervalTier" ? "xmin" : "number"));
      interval.xmin = first.number;
      interval.line = first.line;
      interval.xmax = cls.text == "IntervalTier" ? Time("xmax of " + item, item_field + "xmax") : interval.xmin;
      const Token label = Expect(TokenKind::kString, "the text of " + item);
      CheckUtf8(label, item_field + (cls.text == "IntervalTier" ? "text" : "mark"));
      interval.text = label.text;
      if (interval.xmax < interval.xmin) {
        throw Error("textgrid.interval",
                    item + " ends (" + std::to_string(interval.xmax) + " s) before it starts (" +
                        std::to_string(interval.xmin) + " s)",
                    {.file = file_, .line = interval.line});
      }
      if (!tier.intervals.empty() && interval.xmin + 1e-9 < tier.intervals.back().xmin) {
        throw Error("textgrid.interval",
                    item + " starts (" + std::to_string(interval.xmin) + " s) before the previous one (" +
                        std::to_string(tier.intervals.back().xmin) + " s); intervals must be in time order",
                    {.file = file_, .line = interval.line});
      }
      tier.intervals.push_back(std::move(interval));
    }
    return tier;
  }

  // Only the file's first invalid byte is reported, with the field when it lies in this string.
  void CheckUtf8(const Token& t, const std::string& field) const {
    if (t.invalid_utf8 < 0) return;
    if (t.invalid_utf8 != first_invalid_)
      ThrowInvalidUtf8(text_, static_cast<size_t>(first_invalid_), first_byte_, file_);
    ThrowInvalidUtf8(text_, static_cast<size_t>(t.invalid_utf8), first_byte_, file_, t.invalid_line, field);
  }

  Token Expect(TokenKind kind, const std::string& what) {
    Token t = tokens_.Next();
    if (t.kind != kind) {
      std::string found = KindName(t.kind);
      if (t.kind != TokenKind::kEnd) found += " (" + t.text + ")";
      tokens_.Fail(t.line, "expected " + std::string(KindName(kind)) + " for " + what + ", found " + found);
    }
    return t;
  }

  // A time in seconds: finite (the tokenizer's check) and within [0, kMaxTimingSeconds].
  double Time(const std::string& what, const std::string& field) {
    const Token t = Expect(TokenKind::kNumber, what);
    CheckTime(t, what, field);
    return t.number;
  }

  void CheckTime(const Token& t, const std::string& what, const std::string& field) const {
    if (!(t.number >= 0.0 && t.number <= kMaxTimingSeconds)) {  // also inf (1e999) and nan
      throw Error("textgrid.time",
                  what + " is " + t.text + " s; expected a time within [0, " + FormatNumber(kMaxTimingSeconds) + "] s",
                  {.file = file_, .line = t.line, .field = field});
    }
  }

  int Count(const std::string& what) {
    const Token t = Expect(TokenKind::kNumber, what);
    // Range first: converting a count of 2e34 (or nan) to an integer is undefined (found by tests/fuzz).
    if (!(t.number >= 0 && t.number <= 1e8) || t.number != static_cast<double>(static_cast<long>(t.number))) {
      tokens_.Fail(t.line, "expected a non-negative whole number for " + what + ", found " + t.text);
    }
    return static_cast<int>(t.number);
  }

  Tokenizer tokens_;
  const std::string& text_;
  std::string file_;
  size_t first_byte_ = 0;
  long first_invalid_ = -1;  // offset of the text's first invalid UTF-8 byte, or -1
};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

bool IsSilence(const std::string& text) {
  static const char* const kMarkers[] = {"sil", "sp", "spn", "<sil>", "<sp>", "<p:>", "<eps>"};
  const std::string lower = Lower(text);
  for (const char* m : kMarkers) {
    if (lower == m) return true;
  }
  return text::SplitWords(text).empty();
}

// The file's text as UTF-8, with where it starts in the file (after a byte-order mark) for byte offsets.
struct DecodedText {
  std::string text;
  size_t first_byte = 0;
};

DecodedText Decode(const std::string& b, const std::string& file) {
  auto at = [&](size_t i) { return i < b.size() ? static_cast<unsigned char>(b[i]) : 0x100u; };
  if (b.compare(0, 12, "ooBinaryFile") == 0) {
    throw Error("textgrid.encoding", "binary TextGrid files are not supported; save it from Praat as a text file",
                {.file = file, .line = 1});
  }
  if (at(0) == 0xFF && at(1) == 0xFE) return {DecodeUtf16(b, 2, false, file), 0};
  if (at(0) == 0xFE && at(1) == 0xFF) return {DecodeUtf16(b, 2, true, file), 0};
  if (at(0) == 0 && at(1) != 0 && at(1) < 0x80) return {DecodeUtf16(b, 0, true, file), 0};  // no BOM, ASCII header
  if (at(1) == 0 && at(0) != 0 && at(0) < 0x80) return {DecodeUtf16(b, 0, false, file), 0};
  if (at(0) == 0xEF && at(1) == 0xBB && at(2) == 0xBF) return {b.substr(3), 3};
  return {b, 0};
}

Grid ParseGrid(const std::string& bytes, const std::string& file) {
  const DecodedText decoded = Decode(bytes, file);
  const long bad = FirstInvalidUtf8Byte(decoded.text);
  if (bad < 0) return Parser(decoded.text, file, decoded.first_byte, -1).Parse();
  // The parser names the field when it reaches the bad byte in a string; an error before it (or none: the byte is
  // in a comment) still reports the encoding, so no message quotes the invalid bytes.
  try {
    Parser(decoded.text, file, decoded.first_byte, bad).Parse();
  } catch (const Error& e) {
    if (e.id() == "textgrid.encoding") throw;
  }
  ThrowInvalidUtf8(decoded.text, static_cast<size_t>(bad), decoded.first_byte, file);
}

}  // namespace

std::string DecodeTextGridBytes(const std::string& b, const std::string& file) {
  DecodedText decoded = Decode(b, file);
  if (const long bad = FirstInvalidUtf8Byte(decoded.text); bad >= 0)
    ThrowInvalidUtf8(decoded.text, static_cast<size_t>(bad), decoded.first_byte, file);
  return std::move(decoded.text);
}

bool LooksLikeTextGrid(const std::string& bytes) {
  if (bytes.compare(0, 12, "ooBinaryFile") == 0) return true;
  // The header is ASCII in every supported encoding: drop BOM and UTF-16 zero bytes, then compare.
  std::string head;
  for (size_t i = 0; i < bytes.size() && i < 64; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c != 0 && c < 0x80) head += static_cast<char>(c);
  }
  const size_t start = head.find_first_not_of(" \t\r\n");
  return start != std::string::npos && head.compare(start, 9, "File type") == 0;
}

std::vector<std::string> TextGridTierNames(const std::string& bytes, const std::string& file) {
  std::vector<std::string> names;
  for (const Tier& t : ParseGrid(bytes, file).tiers) names.push_back(t.name);
  return names;
}

ImportedTimings ParseTextGrid(const std::string& bytes, const std::string& file, const TextGridParams& params) {
  CheckTimingsFileSize(bytes.size(), file);
  const Grid grid = ParseGrid(bytes, file);
  const Tier* chosen = nullptr;
  for (const Tier& t : grid.tiers) {
    if (t.tier_class == "IntervalTier" && Lower(t.name) == Lower(params.tier_name)) {
      chosen = &t;
      break;
    }
  }
  for (const Tier& t : grid.tiers) {
    if (chosen == nullptr && t.tier_class == "IntervalTier") chosen = &t;
  }
  if (chosen == nullptr) {
    std::string names;
    for (const Tier& t : grid.tiers)
      names += (names.empty() ? "" : ", ") + ("\"" + t.name + "\" (" + t.tier_class + ")");
    throw Error("textgrid.tier",
                "no IntervalTier to read words from (tiers: " + (names.empty() ? std::string("none") : names) + ")",
                {.file = file, .line = 1});
  }
  ImportedTimings out;
  out.file = file;
  out.duration_ms = grid.xmax * 1000.0;
  out.duration_field = "xmax";
  const std::string tier_field = "item[" + std::to_string(chosen->index) + "]";
  out.words_field = tier_field + ".intervals";
  for (size_t i = 0; i < chosen->intervals.size(); ++i) {
    const Interval& iv = chosen->intervals[i];
    std::string word = Trim(iv.text);
    if (IsSilence(word)) continue;
    out.words.push_back({.word = std::move(word),
                         .start_ms = iv.xmin * 1000.0,
                         .end_ms = iv.xmax * 1000.0,
                         .line = iv.line,
                         .field = out.words_field + "[" + std::to_string(i + 1) + "]"});
  }
  CheckImportedTimings(out);
  if (chosen->xmax < grid.xmax) CheckWordsEndBy(out, chosen->xmax * 1000.0, tier_field + ".xmax");
  return out;
}

ImportedTimings ReadTextGrid(const std::string& path, const TextGridParams& params) {
  return ParseTextGrid(ReadFile(path, kMaxTimingsFileBytes), path, params);
}

}  // namespace gesture::speech
