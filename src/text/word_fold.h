// Unicode folding of words for the word-vector lookup: the same word written "Café", "CAFÉ" or "Cafe\u0301"
// (e + combining acute) must find the same vector. ICU does the Unicode work.
//
// Usage:
//   gesture::text::FoldWord("CAFE\xCC\x81");  // "café" (NFC, full case folding)
//   gesture::text::StripAccents("café");       // "cafe" (NFD, combining marks removed, NFC)
#pragma once

#include <string>
#include <string_view>

namespace gesture::text {

// NFC, then lowercase (root locale), NFC again: "CAFÉ" -> "café", "Straße" -> "straße".
std::string LowerWord(std::string_view utf8);

// NFC, then Unicode full case folding, then NFC again ("Straße" -> "strasse"). Bytes that are not UTF-8 become
// U+FFFD.
std::string FoldWord(std::string_view utf8);

// Decomposes (NFD), drops the non-spacing marks (accents, Unicode category Mn) and recomposes (NFC).
std::string StripAccents(std::string_view utf8);

// True when every byte is ASCII (such words need no folding beyond NormalizeWord's lowercase).
bool IsAscii(std::string_view s);

}  // namespace gesture::text
