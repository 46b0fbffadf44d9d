#include "text/markup.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "text/words.h"

namespace gesture::text {
namespace {

// The error a parse throws, as "id line:column" plus its message, or "(no error)".
struct Failure {
  std::string id;
  int line = 0;
  int column = 0;
  std::string what;
};

Failure FailureOf(std::string_view text) {
  try {
    ParseMarkup(text, {.source = "--text"});
  } catch (const Error& e) {
    return {e.id(), e.where().line, e.where().column, e.what()};
  }
  return {"(no error)"};
}

TEST(MarkupTest, TheIssueExampleGivesPlainTextAndOneOverridePerMarkedWord) {
  const std::string marked =
      "The <mark name=\"gesture:force clip=joy_high\"/>huge wave <mark name=\"gesture:none\"/>crashed on the "
      "<mark name=\"gesture:lead=-40\"/>tiny boat.";
  const MarkedText m = ParseMarkup(marked);
  EXPECT_EQ(m.text, "The huge wave crashed on the tiny boat.");
  ASSERT_EQ(m.overrides.size(), 3u);
  const auto words = SplitWords(m.text);
  ASSERT_EQ(words.size(), 8u);

  EXPECT_EQ(m.overrides[0].word_index, 1);
  EXPECT_EQ(m.overrides[0].word, "huge");
  EXPECT_EQ(words[1].text, "huge");
  EXPECT_EQ(m.overrides[0].action, GestureAction::kForce);
  EXPECT_EQ(m.overrides[0].clip, "joy_high");
  EXPECT_EQ(m.overrides[0].bin, "");
  EXPECT_FALSE(m.overrides[0].lead_ms.has_value());
  EXPECT_EQ(m.overrides[0].line, 1);
  EXPECT_EQ(m.overrides[0].column, 5);

  EXPECT_EQ(m.overrides[1].word_index, 3);
  EXPECT_EQ(words[3].text, "crashed");
  EXPECT_EQ(m.overrides[1].action, GestureAction::kNone);

  EXPECT_EQ(m.overrides[2].word_index, 6);
  EXPECT_EQ(words[6].text, "tiny");
  EXPECT_EQ(m.overrides[2].action, GestureAction::kPredicted);
  EXPECT_EQ(m.overrides[2].lead_ms, -40);
}

TEST(MarkupTest, TextWithoutMarksIsUnchanged) {
  for (const std::string text : {"The huge wave.", "a <b> c", "x < y and <marker> is text, <marks> too", ""}) {
    const MarkedText m = ParseMarkup(text);
    EXPECT_EQ(m.text, text);
    EXPECT_TRUE(m.overrides.empty());
  }
}

TEST(MarkupTest, MarksOnOneWordMergeAndSingleQuotesAndSpacesAreAccepted) {
  const MarkedText m = ParseMarkup(
      "Go <mark name='gesture:force'/> <mark  name = \"gesture:bin=high lead=0\" />now and <mark "
      "name=\"gesture:force bin=low lead=-160\"/>then");
  EXPECT_EQ(m.text, "Go  now and then");
  ASSERT_EQ(m.overrides.size(), 2u);
  EXPECT_EQ(m.overrides[0].word, "now");
  EXPECT_EQ(m.overrides[0].action, GestureAction::kForce);
  EXPECT_EQ(m.overrides[0].bin, "high");
  EXPECT_EQ(m.overrides[0].lead_ms, 0);
  EXPECT_EQ(m.overrides[0].column, 4);  // the first mark of the word
  EXPECT_EQ(m.overrides[1].word_index, 3);
  EXPECT_EQ(m.overrides[1].lead_ms, -160);
}

TEST(MarkupTest, WordIndicesCountTheWordsOfThePlainText) {
  // Contractions, numbers and non-ASCII words segment as SplitWords does; columns count code points.
  const MarkedText m = ParseMarkup(
      "Café, don't pay 3.5 <mark name=\"gesture:force\"/>euros\nor <mark "
      "name=\"gesture:none\"/>naïve ones");
  const auto words = SplitWords(m.text);
  ASSERT_EQ(m.overrides.size(), 2u);
  EXPECT_EQ(words[static_cast<size_t>(m.overrides[0].word_index)].text, "euros");
  EXPECT_EQ(m.overrides[0].word_index, 5);
  EXPECT_EQ(m.overrides[0].column, 21);  // "Café" is 4 code points, 5 bytes
  EXPECT_EQ(words[static_cast<size_t>(m.overrides[1].word_index)].text, "naïve");
  EXPECT_EQ(m.overrides[1].line, 2);
  EXPECT_EQ(m.overrides[1].column, 4);
}

TEST(MarkupTest, AMarkRightAfterAWordAppliesToTheNextOne) {
  const MarkedText m = ParseMarkup("big<mark name=\"gesture:force\"/> wave");
  ASSERT_EQ(m.overrides.size(), 1u);
  EXPECT_EQ(m.overrides[0].word, "wave");
}

TEST(MarkupTest, UnknownKeysNameTheirColumn) {
  const Failure f = FailureOf("The <mark name=\"gesture:force clp=joy_high\"/>huge wave");
  EXPECT_EQ(f.id, "markup.key");
  EXPECT_EQ(f.line, 1);
  EXPECT_EQ(f.column, 31);  // the 'c' of "clp"
  EXPECT_EQ(f.what,
            "[gesture.markup.key] --text:1:31: unknown key 'clp' in gesture mark; expected force, none, clip=NAME, "
            "bin=NAME or lead=MS");
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:\"/>b").id, "markup.key");
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:Force\"/>b").id, "markup.key");
}

TEST(MarkupTest, LeadMustBeAnIntegerInTheTightBand) {
  const Failure out = FailureOf("a <mark name=\"gesture:lead=-200\"/>b");
  EXPECT_EQ(out.id, "markup.value");
  EXPECT_EQ(out.column, 28);
  EXPECT_NE(out.what.find("lead=-200 is outside the tight band; expected lead=MS, an integer number of "
                          "milliseconds in [-160, 0]"),
            std::string::npos)
      << out.what;
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:lead=1\"/>b").id, "markup.value");
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:lead=-40ms\"/>b").column, 31);
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:lead=-4.5\"/>b").id, "markup.value");
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:lead=\"/>b").id, "markup.value");
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:lead\"/>b").id, "markup.value");
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:lead=-\"/>b").id, "markup.value");
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:lead=-99999999999\"/>b").id, "markup.value");
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:force=yes\"/>b").id, "markup.value");
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:force clip=\"/>b").id, "markup.value");
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:force bin=hi/gh\"/>b").column, 35);
}

TEST(MarkupTest, ContradictionsAreConflicts) {
  const Failure both = FailureOf("a <mark name=\"gesture:force\"/><mark name=\"gesture:none\"/>b");
  EXPECT_EQ(both.id, "markup.conflict");
  EXPECT_EQ(both.column, 51);
  EXPECT_NE(both.what.find("'force' and 'none' for the same word 'b'"), std::string::npos) << both.what;
  const Failure twice = FailureOf("a <mark name=\"gesture:lead=-10 lead=-20\"/>b");
  EXPECT_EQ(twice.id, "markup.conflict");
  EXPECT_NE(twice.what.find("already given at column 23"), std::string::npos) << twice.what;
  const Failure clip = FailureOf("a <mark name=\"gesture:clip=joy_high\"/>b");
  EXPECT_EQ(clip.id, "markup.conflict");
  EXPECT_NE(clip.what.find("expected gesture:force clip=NAME"), std::string::npos) << clip.what;
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:bin=high\"/>b").id, "markup.conflict");
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:none lead=-40\"/>b").id, "markup.conflict");
  EXPECT_EQ(FailureOf("a <mark name=\"gesture:force force\"/>b").id, "markup.conflict");
}

TEST(MarkupTest, MalformedMarksAreSyntaxErrors) {
  for (const std::string text :
       {"a <mark>b", "a <mark/>b", "a <mark id=\"gesture:force\"/>b", "a <mark name=gesture:force/>b",
        "a <mark name=\"gesture:force/>b", "a <mark name=\"gesture:force\">b</mark>", "a <mark name=\"gesture:force\"",
        "a <mark name \"gesture:force\"/>b", "a <mark name=\"gesture:force\" x=\"1\"/>b", "<mark"}) {
    EXPECT_EQ(FailureOf(text).id, "markup.syntax") << text;
  }
  const Failure open = FailureOf("Hi <mark name=\"gesture:force\">there");
  EXPECT_EQ(open.column, 30);
  EXPECT_NE(open.what.find("a mark is an empty element"), std::string::npos) << open.what;
}

TEST(MarkupTest, OtherMarkNamesAreRejected) {
  const Failure f = FailureOf("a <mark name=\"gestrue:force\"/>b");
  EXPECT_EQ(f.id, "markup.name");
  EXPECT_EQ(f.column, 15);
  EXPECT_NE(f.what.find("expected a name starting with 'gesture:'"), std::string::npos) << f.what;
}

TEST(MarkupTest, MarksMustStandBeforeAWord) {
  const Failure inside = FailureOf("a hu<mark name=\"gesture:force\"/>ge wave");
  EXPECT_EQ(inside.id, "markup.position");
  EXPECT_EQ(inside.column, 5);
  EXPECT_NE(inside.what.find("mark inside the word 'huge'"), std::string::npos) << inside.what;
  EXPECT_EQ(FailureOf("don<mark name=\"gesture:force\"/>'t").id, "markup.position");
  const Failure last = FailureOf("the end. <mark name=\"gesture:force\"/>");
  EXPECT_EQ(last.id, "markup.position");
  EXPECT_NE(last.what.find("mark with no word after it"), std::string::npos) << last.what;
  EXPECT_EQ(FailureOf("<mark name=\"gesture:none\"/>...").id, "markup.position");
}

TEST(MarkupTest, PositionOfCountsLinesAndCodePoints) {
  EXPECT_EQ(PositionOf("abc", 0).column, 1);
  EXPECT_EQ(PositionOf("abc", 2).column, 3);
  EXPECT_EQ(PositionOf("é\nxé y", 7).line, 2);
  EXPECT_EQ(PositionOf("é\nxé y", 7).column, 4);
}

}  // namespace
}  // namespace gesture::text
