#include "core/utf8.h"

#include <gtest/gtest.h>

namespace gesture {
namespace {

TEST(Utf8Test, AcceptsWellFormedTextUpToU10FFFF) {
  EXPECT_EQ(FirstInvalidUtf8Byte(""), -1);
  EXPECT_EQ(FirstInvalidUtf8Byte("ok caf\xC3\xA9 \xE6\x97\xA5 \xF0\x9F\x98\x80"), -1);
  EXPECT_EQ(FirstInvalidUtf8Byte("\xED\x9F\xBF"), -1);      // U+D7FF, just below the surrogates
  EXPECT_EQ(FirstInvalidUtf8Byte("\xEE\x80\x80"), -1);      // U+E000, just above
  EXPECT_EQ(FirstInvalidUtf8Byte("\xF4\x8F\xBF\xBF"), -1);  // U+10FFFF
  EXPECT_TRUE(IsValidUtf8("na\xC3\xAFve"));
}

TEST(Utf8Test, RefusesSurrogatesOverlongsAndCodePointsAboveU10FFFF) {
  EXPECT_EQ(FirstInvalidUtf8Byte("ab\xED\xA0\x80"), 2);  // U+D800
  EXPECT_EQ(InvalidUtf8Reason("ab\xED\xA0\x80", 2), "a UTF-16 surrogate");
  EXPECT_EQ(FirstInvalidUtf8Byte("\xED\xBF\xBF"), 0);  // U+DFFF
  EXPECT_EQ(FirstInvalidUtf8Byte("a\xC0\x80"), 1);     // overlong U+0000
  EXPECT_EQ(InvalidUtf8Reason("a\xC0\x80", 1), "an overlong encoding");
  EXPECT_EQ(FirstInvalidUtf8Byte("\xC1\xBF"), 0);
  EXPECT_EQ(FirstInvalidUtf8Byte("\xE0\x80\xAF"), 0);      // overlong '/'
  EXPECT_EQ(FirstInvalidUtf8Byte("\xF0\x8F\xBF\xBF"), 0);  // overlong U+FFFF
  EXPECT_EQ(InvalidUtf8Reason("\xF0\x8F\xBF\xBF", 0), "an overlong encoding");
  EXPECT_EQ(FirstInvalidUtf8Byte("x\xF4\x90\x80\x80"), 1);  // U+110000
  EXPECT_EQ(InvalidUtf8Reason("x\xF4\x90\x80\x80", 1), "a code point above U+10FFFF");
  EXPECT_EQ(FirstInvalidUtf8Byte("\xF5\x80\x80\x80"), 0);
  EXPECT_FALSE(IsValidUtf8("\xED\xA0\x80"));
}

TEST(Utf8Test, RefusesTruncatedSequencesAndStrayBytes) {
  EXPECT_EQ(FirstInvalidUtf8Byte("ab\xC3"), 2);
  EXPECT_EQ(InvalidUtf8Reason("ab\xC3", 2), "a truncated sequence");
  EXPECT_EQ(FirstInvalidUtf8Byte("caf\xE9\""), 3);  // Latin-1 'é' before a quote
  EXPECT_EQ(FirstInvalidUtf8Byte("\xE2\x82"), 0);
  EXPECT_EQ(FirstInvalidUtf8Byte("ok\xF0\x9F\x98"), 2);
  EXPECT_EQ(FirstInvalidUtf8Byte("a\xFFz"), 1);
  EXPECT_EQ(InvalidUtf8Reason("a\xFFz", 1), "byte 0xFF cannot start a sequence");
  EXPECT_EQ(FirstInvalidUtf8Byte("\x80"), 0);
  EXPECT_EQ(InvalidUtf8Reason("\x80", 0), "byte 0x80 cannot start a sequence");
}

TEST(Utf8Test, MessageNamesTheFileByte) {
  EXPECT_EQ(InvalidUtf8Message("ab\xED\xA0\x80", 2), "invalid UTF-8 at byte 2 (a UTF-16 surrogate)");
  EXPECT_EQ(InvalidUtf8Message("ab\xC3", 2, 100), "invalid UTF-8 at byte 102 (a truncated sequence)");
}

TEST(Utf8Test, LongTextsInMessagesAreCutAtACodePoint) {
  EXPECT_EQ(ShortenForMessage("short", 40), "short");
  // 39 ASCII bytes then a 2-byte 'é' across the 40-byte cut: the 'é' is left out whole.
  EXPECT_EQ(ShortenForMessage(std::string(39, 'a') + "\xC3\xA9" + "zzz", 40), std::string(39, 'a') + "...");
}

}  // namespace
}  // namespace gesture
