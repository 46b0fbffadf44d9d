#include "core/utf8.h"

#include <cstdio>

namespace gesture {
namespace {

enum class Problem { kNone, kBadLead, kTruncated, kOverlong, kSurrogate, kTooLarge };

struct Sequence {
  Problem problem = Problem::kNone;
  size_t length = 1;
};

bool IsContinuation(unsigned char c) { return (c & 0xC0) == 0x80; }

// Decodes the sequence at `at` (at < text.size()) and says how long it is or what is wrong with it.
Sequence Examine(std::string_view text, size_t at) {
  const auto lead = static_cast<unsigned char>(text[at]);
  if (lead < 0x80) return {};
  size_t length = 0;
  unsigned long cp = 0;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
    cp = lead & 0x1F;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    cp = lead & 0x0F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    cp = lead & 0x07;
  } else if (lead == 0xC0 || lead == 0xC1) {
    return {.problem = Problem::kOverlong};  // would encode U+0000..U+007F in two bytes
  } else if (lead >= 0xF5 && lead <= 0xF7) {
    return {.problem = Problem::kTooLarge};
  } else {
    return {.problem = Problem::kBadLead};  // a continuation byte, or F8..FF
  }
  for (size_t k = 1; k < length; ++k) {
    if (at + k >= text.size() || !IsContinuation(static_cast<unsigned char>(text[at + k])))
      return {.problem = Problem::kTruncated};
    cp = (cp << 6) | (static_cast<unsigned char>(text[at + k]) & 0x3F);
  }
  if ((length == 3 && cp < 0x800) || (length == 4 && cp < 0x10000)) return {.problem = Problem::kOverlong};
  if (cp >= 0xD800 && cp <= 0xDFFF) return {.problem = Problem::kSurrogate};
  if (cp > 0x10FFFF) return {.problem = Problem::kTooLarge};
  return {.length = length};
}

}  // namespace

long FirstInvalidUtf8Byte(std::string_view text) {
  size_t i = 0;
  while (i < text.size()) {
    if (static_cast<unsigned char>(text[i]) < 0x80) {  // ASCII fast path
      ++i;
      continue;
    }
    const Sequence s = Examine(text, i);
    if (s.problem != Problem::kNone) return static_cast<long>(i);
    i += s.length;
  }
  return -1;
}

bool IsValidUtf8(std::string_view text) { return FirstInvalidUtf8Byte(text) < 0; }

std::string InvalidUtf8Reason(std::string_view text, size_t at) {
  if (at >= text.size()) return "a truncated sequence";
  switch (Examine(text, at).problem) {
    case Problem::kNone: return "valid";
    case Problem::kTruncated: return "a truncated sequence";
    case Problem::kOverlong: return "an overlong encoding";
    case Problem::kSurrogate: return "a UTF-16 surrogate";
    case Problem::kTooLarge: return "a code point above U+10FFFF";
    case Problem::kBadLead: break;
  }
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(text[at])));
  return std::string("byte ") + hex + " cannot start a sequence";
}

std::string InvalidUtf8Message(std::string_view text, size_t at, size_t first_byte) {
  return "invalid UTF-8 at byte " + std::to_string(first_byte + at) + " (" + InvalidUtf8Reason(text, at) + ")";
}

std::string ShortenForMessage(std::string_view text, size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  size_t cut = max_bytes;
  while (cut > 0 && IsContinuation(static_cast<unsigned char>(text[cut]))) --cut;
  return std::string(text.substr(0, cut)) + "...";
}

}  // namespace gesture
