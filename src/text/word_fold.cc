#include "text/word_fold.h"

#include <unicode/locid.h>
#include <unicode/normalizer2.h>
#include <unicode/uchar.h>
#include <unicode/unistr.h>

#include "core/error.h"

namespace gesture::text {
namespace {

const icu::Normalizer2& Normalizer(bool nfc) {
  UErrorCode status = U_ZERO_ERROR;
  const icu::Normalizer2* n = nfc ? icu::Normalizer2::getNFCInstance(status) : icu::Normalizer2::getNFDInstance(status);
  if (U_FAILURE(status) || n == nullptr) {
    throw Error("text.unicode", std::string("ICU normalizer unavailable: ") + u_errorName(status));
  }
  return *n;
}

icu::UnicodeString Normalize(bool nfc, const icu::UnicodeString& s) {
  UErrorCode status = U_ZERO_ERROR;
  icu::UnicodeString out = Normalizer(nfc).normalize(s, status);
  if (U_FAILURE(status)) throw Error("text.unicode", std::string("ICU normalization failed: ") + u_errorName(status));
  return out;
}

std::string ToUtf8(const icu::UnicodeString& s) {
  std::string out;
  s.toUTF8String(out);
  return out;
}

icu::UnicodeString FromUtf8(std::string_view s) {
  return icu::UnicodeString::fromUTF8(icu::StringPiece(s.data(), static_cast<int32_t>(s.size())));
}

}  // namespace

bool IsAscii(std::string_view s) {
  for (char c : s) {
    if (static_cast<unsigned char>(c) >= 0x80) return false;
  }
  return true;
}

std::string LowerWord(std::string_view utf8) {
  icu::UnicodeString u = Normalize(true, FromUtf8(utf8));
  u.toLower(icu::Locale::getRoot());
  return ToUtf8(Normalize(true, u));
}

std::string FoldWord(std::string_view utf8) {
  icu::UnicodeString u = Normalize(true, FromUtf8(utf8));
  u.foldCase(U_FOLD_CASE_DEFAULT);
  return ToUtf8(Normalize(true, u));
}

std::string StripAccents(std::string_view utf8) {
  const icu::UnicodeString decomposed = Normalize(false, FromUtf8(utf8));
  icu::UnicodeString kept;
  for (int32_t i = 0; i < decomposed.length();) {
    const UChar32 c = decomposed.char32At(i);
    if (u_charType(c) != U_NON_SPACING_MARK) kept.append(c);
    i += U16_LENGTH(c);
  }
  return ToUtf8(Normalize(true, kept));
}

}  // namespace gesture::text
