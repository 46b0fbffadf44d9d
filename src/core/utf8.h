// Strict UTF-8 validation (RFC 3629, Unicode table 3-7): what every reader of user text checks before the text
// reaches a JSON writer, a synthesizer or a message.
//
// Usage:
//   if (const long bad = gesture::FirstInvalidUtf8Byte(label); bad >= 0)
//     throw Error(id, gesture::InvalidUtf8Message(label, static_cast<size_t>(bad)), where);
//   // "invalid UTF-8 at byte 3 (a UTF-16 surrogate)"
//
// Valid means: every sequence is the shortest form of its code point (no overlongs such as C0 80 or E0 80 80),
// no UTF-16 surrogate (U+D800..U+DFFF, encoded ED A0 80..ED BF BF), no code point above U+10FFFF (F4 90 and up,
// F5..FF), and no sequence cut short by the end of the text or a byte that is not a continuation byte.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace gesture {

// Byte offset of the first byte of the first invalid sequence, or -1 when `text` is valid UTF-8.
long FirstInvalidUtf8Byte(std::string_view text);

bool IsValidUtf8(std::string_view text);

// What is wrong with the sequence starting at byte `at` (an offset FirstInvalidUtf8Byte returned), in words:
// "a UTF-16 surrogate", "an overlong encoding", "a code point above U+10FFFF", "a truncated sequence",
// "byte 0xFF cannot start a sequence".
std::string InvalidUtf8Reason(std::string_view text, size_t at);

// "invalid UTF-8 at byte <first_byte + at> (<reason>)": `first_byte` is where `text` starts in the file, so that
// the byte named is the file's.
std::string InvalidUtf8Message(std::string_view text, size_t at, size_t first_byte = 0);

// `text` as a message quotes it: whole when at most `max_bytes` long, else its first `max_bytes` bytes cut back to
// a code point boundary, then "..." (a 1 MB word or key must not become a 1 MB message, nor cut a character).
std::string ShortenForMessage(std::string_view text, size_t max_bytes);

}  // namespace gesture
