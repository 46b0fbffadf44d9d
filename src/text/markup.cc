#include "text/markup.h"

#include <algorithm>
#include <map>

#include "core/error.h"
#include "text/words.h"

namespace gesture::text {
namespace {

constexpr std::string_view kOpen = "<mark";
constexpr std::string_view kPrefix = "gesture:";
constexpr const char* kExpectedKeys = "expected force, none, clip=NAME, bin=NAME or lead=MS";
constexpr const char* kExpectedMark = "expected <mark name=\"gesture:...\"/>";

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

bool IsNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
}

// One item of a gesture mark ("force", "clip=joy_high"), with its byte offset in the marked-up text.
struct Item {
  std::string key;
  std::optional<std::string> value;  // after '='
  size_t offset = 0;
};

struct Mark {
  size_t plain_pos = 0;  // where it sat in the plain text
  size_t offset = 0;     // of its '<' in the marked-up text
  std::vector<Item> items;
};

// What the marks of one word set so far, with where each key was given (for conflict errors).
struct Pending {
  WordOverride value;
  std::optional<size_t> force_at, none_at, clip_at, bin_at, lead_at;
};

class Parser {
 public:
  Parser(std::string_view text, const MarkupParams& params) : text_(text), params_(params) {}

  [[noreturn]] void Fail(const char* id, size_t offset, const std::string& message) const {
    const TextPosition pos = PositionOf(text_, offset);
    throw Error(id, message, {.file = params_.source, .line = pos.line, .column = pos.column});
  }

  void SkipSpace(size_t& i) const {
    while (i < text_.size() && IsSpace(text_[i])) ++i;
  }

  // Parses the mark whose "<mark" starts at `begin`; returns the offset just after its "/>".
  size_t ParseMark(size_t begin, Mark& mark) const {
    size_t i = begin + kOpen.size();
    SkipSpace(i);
    if (text_.compare(i, 4, "name") != 0 || (i + 4 < text_.size() && IsNameChar(text_[i + 4]))) {
      Fail("markup.syntax", i, std::string("a mark takes one attribute, name; ") + kExpectedMark);
    }
    i += 4;
    SkipSpace(i);
    if (i >= text_.size() || text_[i] != '=') Fail("markup.syntax", i, std::string("'=' after name; ") + kExpectedMark);
    ++i;
    SkipSpace(i);
    if (i >= text_.size() || (text_[i] != '"' && text_[i] != '\'')) {
      Fail("markup.syntax", i, std::string("the name value must be quoted; ") + kExpectedMark);
    }
    const char quote = text_[i];
    const size_t value_begin = i + 1;
    const size_t value_end = text_.find_first_of(std::string(1, quote) + "<>", value_begin);
    if (value_end == std::string_view::npos || text_[value_end] != quote) {
      Fail("markup.syntax", i, std::string("the name value has no closing ") + quote + "; " + kExpectedMark);
    }
    i = value_end + 1;
    SkipSpace(i);
    if (text_.compare(i, 2, "/>") != 0) {
      if (i < text_.size() && text_[i] == '>') {
        Fail("markup.syntax", i, "'/>': a mark is an empty element (<mark name=\"...\"/>), not <mark ...>");
      }
      Fail("markup.syntax", i, std::string("'/>' after the name value; ") + kExpectedMark);
    }
    ParseName(value_begin, value_end, mark);
    return i + 2;
  }

  void ParseName(size_t begin, size_t end, Mark& mark) const {
    const std::string_view name = text_.substr(begin, end - begin);
    if (name.substr(0, kPrefix.size()) != kPrefix) {
      Fail("markup.name", begin,
           "mark name '" + std::string(name) + "' is not a gesture mark; expected a name starting with 'gesture:' (" +
               kExpectedKeys + ")");
    }
    size_t i = begin + kPrefix.size();
    while (true) {
      while (i < end && IsSpace(text_[i])) ++i;
      if (i >= end) break;
      const size_t item_begin = i;
      while (i < end && !IsSpace(text_[i])) ++i;
      const std::string_view token = text_.substr(item_begin, i - item_begin);
      Item item;
      item.offset = item_begin;
      const size_t eq = token.find('=');
      item.key = std::string(token.substr(0, eq));
      if (eq != std::string_view::npos) item.value = std::string(token.substr(eq + 1));
      CheckItem(item);
      mark.items.push_back(std::move(item));
    }
    if (mark.items.empty()) Fail("markup.key", begin, std::string("empty gesture mark; ") + kExpectedKeys);
  }

  void CheckItem(const Item& item) const {
    const size_t value_offset = item.offset + item.key.size() + 1;
    if (item.key == "force" || item.key == "none") {
      if (item.value)
        Fail("markup.value", item.offset, "'" + item.key + "' takes no value (write just " + item.key + ")");
      return;
    }
    if (item.key == "clip" || item.key == "bin") {
      const std::string what = item.key == "clip" ? "a clip name" : "a bin name";
      if (!item.value || item.value->empty()) {
        Fail("markup.value", item.offset, item.key + "= needs " + what + " (" + item.key + "=NAME)");
      }
      for (size_t k = 0; k < item.value->size(); ++k) {
        if (!IsNameChar((*item.value)[k])) {
          Fail("markup.value", value_offset + k,
               item.key + "='" + *item.value + "': expected " + what + " of letters, digits, '_', '-' or '.'");
        }
      }
      return;
    }
    if (item.key == "lead") {
      const std::string expected = "expected lead=MS, an integer number of milliseconds in [" +
                                   std::to_string(kMarkupLeadMinMs) + ", " + std::to_string(kMarkupLeadMaxMs) +
                                   "] (the tight band, stroke - word onset)";
      if (!item.value || item.value->empty()) Fail("markup.value", item.offset, expected);
      const std::string& v = *item.value;
      size_t k = (v[0] == '-' || v[0] == '+') ? 1 : 0;
      if (k == v.size()) Fail("markup.value", value_offset, "lead='" + v + "': " + expected);
      for (; k < v.size(); ++k) {
        if (v[k] < '0' || v[k] > '9') Fail("markup.value", value_offset + k, "lead='" + v + "': " + expected);
      }
      if (v.size() > 6) Fail("markup.value", value_offset, "lead='" + v + "': " + expected);
      const int ms = std::stoi(v);
      if (ms < kMarkupLeadMinMs || ms > kMarkupLeadMaxMs) {
        Fail("markup.value", value_offset, "lead=" + v + " is outside the tight band; " + expected);
      }
      return;
    }
    Fail("markup.key", item.offset, "unknown key '" + item.key + "' in gesture mark; " + kExpectedKeys);
  }

  // Adds one mark's items to the word's pending override.
  void Merge(Pending& p, const Item& item) const {
    WordOverride& o = p.value;
    auto twice = [&](const std::optional<size_t>& at, const std::string& what) {
      if (at) {
        const TextPosition first = PositionOf(text_, *at);
        Fail("markup.conflict", item.offset,
             what + " for the word '" + o.word + "' was already given at column " + std::to_string(first.column) +
                 (first.line > 1 ? " of line " + std::to_string(first.line) : "") + "; give each key once per word");
      }
    };
    if (item.key == "force" || item.key == "none") {
      const bool force = item.key == "force";
      twice(force ? p.force_at : p.none_at, "'" + item.key + "'");
      const auto& other = force ? p.none_at : p.force_at;
      if (other) {
        Fail("markup.conflict", item.offset,
             "'force' and 'none' for the same word '" + o.word + "'; expected one of them");
      }
      (force ? p.force_at : p.none_at) = item.offset;
      o.action = force ? GestureAction::kForce : GestureAction::kNone;
    } else if (item.key == "clip") {
      twice(p.clip_at, "clip=");
      p.clip_at = item.offset;
      o.clip = *item.value;
    } else if (item.key == "bin") {
      twice(p.bin_at, "bin=");
      p.bin_at = item.offset;
      o.bin = *item.value;
    } else {
      twice(p.lead_at, "lead=");
      p.lead_at = item.offset;
      o.lead_ms = std::stoi(*item.value);
    }
  }

  // Rules that need every mark of the word: clip/bin only with force; nothing else with none.
  void Finish(const Pending& p) const {
    const WordOverride& o = p.value;
    for (const auto& [at, key] : {std::pair{p.clip_at, "clip="}, std::pair{p.bin_at, "bin="}}) {
      if (at && !p.force_at) {
        Fail("markup.conflict", *at,
             std::string(key) + " without 'force' for the word '" + o.word + "'; expected gesture:force " + key +
                 "NAME");
      }
    }
    if (p.none_at && p.lead_at) {
      Fail("markup.conflict", *p.lead_at,
           "lead= with 'none' for the word '" + o.word +
               "': a suppressed word has no stroke to move; expected one "
               "of them");
    }
  }

  MarkedText Run() const {
    MarkedText out;
    std::vector<Mark> marks;
    size_t i = 0;
    size_t copied = 0;  // text_[copied, i) is plain text not yet appended
    while (true) {
      const size_t at = text_.find(kOpen, i);
      if (at == std::string_view::npos) break;
      const size_t after = at + kOpen.size();
      // "<marker" or "<marks" are ordinary text; "<mark", "<mark ", "<mark/" and "<mark>" start a mark.
      if (after < text_.size() && IsNameChar(text_[after])) {
        i = after;
        continue;
      }
      out.text.append(text_.substr(copied, at - copied));
      Mark mark;
      mark.plain_pos = out.text.size();
      mark.offset = at;
      i = copied = ParseMark(at, mark);
      marks.push_back(std::move(mark));
    }
    out.text.append(text_.substr(copied));
    if (marks.empty()) return out;

    const std::vector<TextWord> words = SplitWords(out.text);
    std::map<int, Pending> by_word;
    for (const Mark& mark : marks) {
      const auto next = std::find_if(words.begin(), words.end(), [&](const TextWord& w) {
        return static_cast<size_t>(w.char_end) > mark.plain_pos;
      });
      if (next == words.end()) {
        Fail("markup.position", mark.offset, "mark with no word after it; expected a mark right before a word");
      }
      if (static_cast<size_t>(next->char_begin) < mark.plain_pos) {
        Fail("markup.position", mark.offset,
             "mark inside the word '" + next->text +
                 "'; expected a mark before a word (between words, or right "
                 "before the word's first letter)");
      }
      const int index = static_cast<int>(next - words.begin());
      auto [it, fresh] = by_word.try_emplace(index);
      Pending& p = it->second;
      if (fresh) {
        const TextPosition pos = PositionOf(text_, mark.offset);
        p.value.word_index = index;
        p.value.word = next->text;
        p.value.source = params_.source;
        p.value.line = pos.line;
        p.value.column = pos.column;
      }
      for (const Item& item : mark.items) Merge(p, item);
    }
    for (auto& [index, p] : by_word) {
      Finish(p);
      out.overrides.push_back(std::move(p.value));
    }
    return out;
  }

 private:
  std::string_view text_;
  const MarkupParams& params_;
};

}  // namespace

const char* GestureActionName(GestureAction action) {
  switch (action) {
    case GestureAction::kForce: return "force";
    case GestureAction::kNone: return "none";
    case GestureAction::kPredicted: break;
  }
  return "predicted";
}

TextPosition PositionOf(std::string_view utf8, size_t byte_offset) {
  TextPosition pos;
  byte_offset = std::min(byte_offset, utf8.size());
  for (size_t i = 0; i < byte_offset; ++i) {
    const unsigned char c = static_cast<unsigned char>(utf8[i]);
    if (c == '\n') {
      ++pos.line;
      pos.column = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++pos.column;
    }
  }
  return pos;
}

MarkedText ParseMarkup(std::string_view utf8, const MarkupParams& params) { return Parser(utf8, params).Run(); }

}  // namespace gesture::text
