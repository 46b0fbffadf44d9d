// The Unicode steps of the word-vector lookup, one by one (word_vectors_test checks the lookup that uses them).
// Strings are UTF-8 (\u escapes in narrow literals), so the test says which code points it means.
#include "text/word_fold.h"

#include <gtest/gtest.h>

namespace gesture::text {
namespace {

const std::string kCafe = "caf\u00E9";             // é composed
const std::string kCafeDecomposed = "cafe\u0301";  // e + combining acute
const std::string kCafeUpperDecomposed = "CAFE\u0301";
const std::string kStrasse = "Stra\u00DFe";                 // Straße
const std::string kOdosUpper = "\u039F\u0394\u039F\u03A3";  // ΟΔΟΣ

TEST(WordFoldTest, LowerWordIsNfcLowercase) {
  EXPECT_EQ(LowerWord("CAF\u00C9"), kCafe);
  EXPECT_EQ(LowerWord(kCafeUpperDecomposed), kCafe);
  EXPECT_EQ(LowerWord(kCafeDecomposed), kCafe);
  EXPECT_EQ(LowerWord(kStrasse), "stra\u00DFe");                 // ß stays: lowercase, not folding
  EXPECT_EQ(LowerWord(kOdosUpper), "\u03BF\u03B4\u03BF\u03C2");  // οδος: final sigma at the end
  // Root locale, not Turkish: U+0130 (İ) becomes i + U+0307, which NFC cannot compose.
  EXPECT_EQ(LowerWord("\u0130"), "i\u0307");
  EXPECT_EQ(LowerWord("\uFB01ne"), "\uFB01ne");  // the ligature has no lowercase of its own
  EXPECT_EQ(LowerWord(""), "");
}

TEST(WordFoldTest, FoldWordIsNfcFullCaseFolding) {
  EXPECT_EQ(FoldWord(kStrasse), "strasse");
  EXPECT_EQ(FoldWord(kCafeUpperDecomposed), kCafe);
  EXPECT_EQ(FoldWord("CAF\u00C9"), kCafe);
  EXPECT_EQ(FoldWord(kOdosUpper), "\u03BF\u03B4\u03BF\u03C3");  // οδοσ: folding has no final form
  EXPECT_EQ(FoldWord("\uFB01ne"), "fine");                      // U+FB01 ligature fi
  EXPECT_EQ(FoldWord("HELLO"), "hello");
}

TEST(WordFoldTest, InvalidUtf8BecomesReplacementCharacters) {
  EXPECT_EQ(FoldWord(std::string("a\xFF") + "b"), "a\uFFFDb");
  EXPECT_EQ(LowerWord("A\xC3"), "a\uFFFD");  // truncated sequence
}

TEST(WordFoldTest, StripAccentsDropsCombiningMarksOnly) {
  EXPECT_EQ(StripAccents(kCafe), "cafe");
  EXPECT_EQ(StripAccents(kCafeDecomposed), "cafe");
  EXPECT_EQ(StripAccents("\u00C5ngstr\u00F6m"), "Angstrom");  // Ångström
  EXPECT_EQ(StripAccents("na\u00EFve"), "naive");             // naïve
  // No decomposition, so nothing to strip: ß, ø; Hangul decomposes into letters (not marks) and recomposes.
  EXPECT_EQ(StripAccents(kStrasse), kStrasse);
  EXPECT_EQ(StripAccents("\u00F8l"), "\u00F8l");
  EXPECT_EQ(StripAccents("\uD55C"), "\uD55C");  // 한
  EXPECT_EQ(StripAccents("plain"), "plain");
}

TEST(WordFoldTest, IsAscii) {
  EXPECT_TRUE(IsAscii(""));
  EXPECT_TRUE(IsAscii("don't"));
  EXPECT_TRUE(IsAscii("\x7F"));
  EXPECT_FALSE(IsAscii(kCafe));
  EXPECT_FALSE(IsAscii("\x80"));
}

}  // namespace
}  // namespace gesture::text
