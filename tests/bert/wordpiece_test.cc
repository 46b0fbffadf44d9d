// The tokenizer on a fixture vocabulary; every expected id list is written from the algorithm's definition
// (src/bert/wordpiece.h), not from running the code.
#include "bert/wordpiece.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace gesture::bert {
namespace {

using testing::ErrorId;

// id:                       0        1        2        3        4      5       6      7      8    9    10   11
const std::vector<std::string> kVocab = {"[PAD]", "[UNK]", "[CLS]", "[SEP]", "the", "cafe", "##s", "don", "'", "t", ",",
                                         ".",
                                         // 12  13   14     15     16    17       18        19   20
                                         "!", "3", "##1", "##4", "un", "##aff", "##able", "a", "##a",
                                         // 21        22        23   24       25       26    27          28
                                         "\u4f60", "resume", "$", "hello", "##llo", "he", "\u00f8", "##\u00f8"};

WordPieceTokenizer Fixture(TokenizerOptions o = {}) { return WordPieceTokenizer(kVocab, o, "fixture"); }

std::vector<int> Ids(const std::string& text, int max_tokens = 512) { return Fixture().Encode(text, max_tokens); }

TEST(WordPieceTest, BasicTokenizerSplitsPunctuationLowercasesAndStripsAccents) {
  EXPECT_EQ(BasicTokenize("H\u00e9llo, WORLD!", {}), (std::vector<std::string>{"hello", ",", "world", "!"}));
  // Unicode punctuation (Pd em dash, Pi/Pf quotes) splits like ASCII punctuation; ☃ (So) is not punctuation.
  EXPECT_EQ(BasicTokenize("a\u2014b \u201cq\u201d \u2603x", {}),
            (std::vector<std::string>{"a", "\u2014", "b", "\u201c", "q", "\u201d", "\u2603x"}));
  TokenizerOptions cased;
  cased.do_lower_case = false;
  cased.strip_accents = false;
  EXPECT_EQ(BasicTokenize("Caf\u00e9.", cased), (std::vector<std::string>{"Caf\u00e9", "."}));
  // NFD input (e + combining acute) gives the same word as the precomposed form.
  EXPECT_EQ(BasicTokenize("cafe\u0301", {}), (std::vector<std::string>{"cafe"}));
}

TEST(WordPieceTest, AccentsAndCase) {
  // the cafe ' s: "s" is only in the vocabulary as the continuation ##s, so the word "s" is [UNK].
  EXPECT_EQ(Ids("The CAF\u00c9's"), (std::vector<int>{2, 4, 5, 8, 1, 3}));
  // the cafes: cafe + ##s.
  EXPECT_EQ(Ids("the caf\u00e9s"), (std::vector<int>{2, 4, 5, 6, 3}));
  TokenizerOptions keep;
  keep.do_lower_case = false;
  keep.strip_accents = false;
  EXPECT_EQ(Fixture(keep).Encode("The caf\u00e9", 512), (std::vector<int>{2, 1, 1, 3}));
}

TEST(WordPieceTest, ContractionsAndPunctuation) {
  EXPECT_EQ(Ids("Don't!"), (std::vector<int>{2, 7, 8, 9, 12, 3}));
  // the — cafe: the em dash is split off (Unicode P*) and is not in the vocabulary.
  EXPECT_EQ(Ids("the\u2014cafe"), (std::vector<int>{2, 4, 1, 5, 3}));
}

TEST(WordPieceTest, Numbers) {
  // résumé , 3 ##1 ##4 . $ : "314" is 3 + ##1 + ##4 (longest match first at every position).
  EXPECT_EQ(Ids("R\u00c9SUM\u00c9, 314.$"), (std::vector<int>{2, 22, 10, 13, 14, 15, 11, 23, 3}));
}

TEST(WordPieceTest, GreedyLongestMatchAndContinuations) {
  EXPECT_EQ(Ids("unaffable"), (std::vector<int>{2, 16, 17, 18, 3}));
  EXPECT_EQ(Ids("hello"), (std::vector<int>{2, 24, 3}));  // whole word, not he + ##llo
  EXPECT_EQ(Fixture().Pieces("hello unaffable"), (std::vector<std::string>{"hello", "un", "##aff", "##able"}));
  // un matches but ##x does not: the whole word becomes one [UNK], not un + [UNK].
  EXPECT_EQ(Ids("unx the"), (std::vector<int>{2, 1, 4, 3}));
}

TEST(WordPieceTest, UnknownCharactersAndCjk) {
  EXPECT_EQ(Ids("\u2603 the"), (std::vector<int>{2, 1, 4, 3}));
  // CJK ideographs are words of their own, even inside a word.
  EXPECT_EQ(Ids("\u4f60\u4f60"), (std::vector<int>{2, 21, 21, 3}));
  EXPECT_EQ(Ids("x\u4f60the"), (std::vector<int>{2, 1, 21, 4, 3}));
}

TEST(WordPieceTest, CleaningControlAndWhitespace) {
  // Tab and NO-BREAK SPACE (Zs) separate words; U+0001 (Cc), U+200B (Cf) and U+0000 are dropped.
  EXPECT_EQ(Ids(std::string("\tthe\u00a0ca\u200bfe\x01") + std::string(1, '\0') + "s"),
            (std::vector<int>{2, 4, 5, 6, 3}));
  EXPECT_EQ(Ids(""), (std::vector<int>{2, 3}));
  EXPECT_EQ(Ids(" \r\n "), (std::vector<int>{2, 3}));
  EXPECT_EQ(Ids("the \xff cafe"), (std::vector<int>{2, 4, 5, 3}));  // an invalid UTF-8 byte reads as U+FFFD: dropped
}

TEST(WordPieceTest, VeryLongWordIsUnknown) {
  // 100 code points: a ##a x 99. 101: [UNK]. Counted in code points: 100 x ø (200 bytes) still splits.
  std::vector<int> hundred = {2, 19};
  hundred.insert(hundred.end(), 99, 20);
  hundred.push_back(3);
  EXPECT_EQ(Ids(std::string(100, 'a')), hundred);
  EXPECT_EQ(Ids(std::string(101, 'a')), (std::vector<int>{2, 1, 3}));
  std::string oslash;
  for (int i = 0; i < 100; ++i) oslash += "\u00f8";
  EXPECT_EQ(Ids(oslash).size(), 102u);
  EXPECT_EQ(Ids(oslash)[1], 27);
  EXPECT_EQ(Ids(oslash)[100], 28);
  EXPECT_EQ(Ids(oslash + "\u00f8"), (std::vector<int>{2, 1, 3}));
  // Accents are stripped before counting: 101 x ä is 101 x a.
  std::string umlauts;
  for (int i = 0; i < 101; ++i) umlauts += "\u00e4";
  EXPECT_EQ(Ids(umlauts), (std::vector<int>{2, 1, 3}));
}

TEST(WordPieceTest, TruncatesToMaxTokensKeepingClsAndSep) {
  EXPECT_EQ(Ids("the the the the", 4), (std::vector<int>{2, 4, 4, 3}));
  EXPECT_EQ(Ids("the the", 2), (std::vector<int>{2, 3}));
  EXPECT_EQ(ErrorId([] { Ids("the", 1); }), "bert.config");
}

TEST(WordPieceTest, VocabularyErrors) {
  EXPECT_EQ(ErrorId([] { WordPieceTokenizer({}, {}, "v"); }), "bert.vocab");
  EXPECT_EQ(ErrorId([] { WordPieceTokenizer({"[UNK]", "[CLS]", "the"}, {}, "v"); }), "bert.vocab");  // no [SEP]
  const std::string dir = testing::TempDir();
  EXPECT_EQ(ErrorId([&] { WordPieceTokenizer::FromFolder(dir); }), "bert.folder");
  testing::WriteBytes(dir + "/vocab.txt", "[UNK]\n[CLS]\n[SEP]\nThe\n");
  testing::WriteBytes(dir + "/tokenizer_config.json", R"({"do_lower_case": false, "strip_accents": null})");
  const auto cased = WordPieceTokenizer::FromFolder(dir);
  EXPECT_FALSE(cased.options().do_lower_case);
  EXPECT_FALSE(cased.options().strip_accents);  // null follows do_lower_case
  EXPECT_EQ(cased.Encode("The", 8), (std::vector<int>{1, 3, 2}));
  testing::WriteBytes(dir + "/tokenizer_config.json", R"({"do_lower_case": "yes"})");
  EXPECT_EQ(ErrorId([&] { WordPieceTokenizer::FromFolder(dir); }), "bert.tokenizer_config");
}

}  // namespace
}  // namespace gesture::bert
