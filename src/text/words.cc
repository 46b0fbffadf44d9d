#include "text/words.h"

namespace gesture::text {
namespace {

// Length in bytes of the UTF-8 sequence starting with `lead` (1 for invalid lead bytes, so we always advance).
int SequenceLength(unsigned char lead) {
  if (lead < 0x80) return 1;
  if ((lead >> 5) == 0x6) return 2;
  if ((lead >> 4) == 0xE) return 3;
  if ((lead >> 3) == 0x1E) return 4;
  return 1;
}

bool IsRightQuote(std::string_view s, size_t i) { return s.compare(i, 3, "\xE2\x80\x99") == 0; }

// Joiners are word characters only between two word characters.
int JoinerLength(std::string_view s, size_t i) {
  if (s[i] == '\'' || s[i] == '-') return 1;
  if (IsRightQuote(s, i)) return 3;
  return 0;
}

bool IsWordStart(std::string_view s, size_t i) {
  const unsigned char c = static_cast<unsigned char>(s[i]);
  if (c < 0x80) return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
  if (IsRightQuote(s, i)) return false;
  // Other non-ASCII punctuation in the General Punctuation block (U+2000-U+206F: dashes, quotes, ellipsis)
  // separates words.
  if (c == 0xE2 && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) == 0x80) return false;
  if (c == 0xC2 && i + 1 < s.size()) {
    const unsigned char next = static_cast<unsigned char>(s[i + 1]);
    if (next < 0xC0) return false;  // Latin-1 punctuation and symbols (NBSP, «, », ¡, ¿, ...)
  }
  return true;
}

}  // namespace

std::string NormalizeWord(std::string_view word) {
  std::string out;
  out.reserve(word.size());
  for (size_t i = 0; i < word.size(); ++i) {
    if (IsRightQuote(word, i)) {
      out += '\'';
      i += 2;
      continue;
    }
    char c = word[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    out += c;
  }
  return out;
}

std::vector<TextWord> SplitWords(std::string_view s) {
  std::vector<TextWord> words;
  size_t i = 0;
  while (i < s.size()) {
    if (!IsWordStart(s, i)) {
      i += static_cast<size_t>(SequenceLength(static_cast<unsigned char>(s[i])));
      continue;
    }
    const size_t begin = i;
    while (i < s.size()) {
      if (IsWordStart(s, i)) {
        i += static_cast<size_t>(SequenceLength(static_cast<unsigned char>(s[i])));
        continue;
      }
      const int joiner = JoinerLength(s, i);
      if (joiner > 0 && i + static_cast<size_t>(joiner) < s.size() && IsWordStart(s, i + static_cast<size_t>(joiner))) {
        i += static_cast<size_t>(joiner);
        continue;
      }
      break;
    }
    TextWord word;
    word.text = std::string(s.substr(begin, i - begin));
    word.normalized = NormalizeWord(word.text);
    word.char_begin = static_cast<int>(begin);
    word.char_end = static_cast<int>(i);
    words.push_back(std::move(word));
  }
  return words;
}

}  // namespace gesture::text
