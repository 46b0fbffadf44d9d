#include "text/words.h"

#include <gtest/gtest.h>

namespace gesture::text {
namespace {

std::vector<std::string> Texts(const std::vector<TextWord>& words) {
  std::vector<std::string> out;
  for (const auto& w : words) out.push_back(w.text);
  return out;
}

TEST(SplitWordsTest, PunctuationSeparatesAndContractionsStayWhole) {
  auto words = SplitWords("Well, I don't know -- it's well-known!");
  EXPECT_EQ(Texts(words), (std::vector<std::string>{"Well", "I", "don't", "know", "it's", "well-known"}));
  EXPECT_EQ(words[0].normalized, "well");
  EXPECT_EQ(words[2].char_begin, 8);
  EXPECT_EQ(words[2].char_end, 13);
}

TEST(SplitWordsTest, NumbersAndUtf8) {
  auto words = SplitWords("Café costs 3.5 euros\xE2\x80\x94 naïve \xE2\x80\x9Cyes\xE2\x80\x9D");
  EXPECT_EQ(Texts(words), (std::vector<std::string>{"Café", "costs", "3", "5", "euros", "naïve", "yes"}));
}

TEST(SplitWordsTest, CurlyApostropheIsNormalized) {
  auto words = SplitWords("Don\xE2\x80\x99t 'quote'");
  ASSERT_EQ(words.size(), 2u);
  EXPECT_EQ(words[0].normalized, "don't");
  EXPECT_EQ(words[1].text, "quote");
}

TEST(SplitWordsTest, OffsetsPointBackIntoTheText) {
  const std::string text = "  Hello,   world. ";
  for (const auto& w : SplitWords(text)) {
    EXPECT_EQ(text.substr(static_cast<size_t>(w.char_begin), static_cast<size_t>(w.char_end - w.char_begin)), w.text);
  }
  EXPECT_TRUE(SplitWords("  ...  ").empty());
}

}  // namespace
}  // namespace gesture::text
