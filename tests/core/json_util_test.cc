#include "core/json_util.h"

#include <gtest/gtest.h>

#include "support/error_id.h"

namespace gesture {
namespace {

using testing::ErrorWhat;

TEST(JsonUtilTest, SyntaxErrorsNameFileLineAndColumn) {
  EXPECT_EQ(ErrorWhat([] { ParseJsonText("{\n  \"a\": 1,\n  \"b\": x\n}", "f.json", "x.json"); }),
            "[gesture.x.json] f.json:3:8: invalid JSON: syntax error while parsing value - invalid literal; "
            "last read: '\"b\": x'");
  EXPECT_EQ(ErrorWhat([] { ParseJsonText("", "f.json", "x.json"); }),
            "[gesture.x.json] f.json:1:1: invalid JSON: syntax error while parsing value - unexpected end of input; "
            "expected '[', '{', or a literal");
}

// nlohmann throws out_of_range.406 (not a parse_error) for 1e999: it must come out as our error with its line.
TEST(JsonUtilTest, DuplicateKeysAreRefusedWithBothPlaces) {
  const std::string text = "{\n  \"words\": [\n    {\"text\": \"a\", \"start\": 0.1, \"start\": 0.2}\n  ]\n}\n";
  try {
    ParseJsonText(text, "take.json", "timings.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "timings.json");
    EXPECT_EQ(e.where().file, "take.json");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.where().column, 33);
    EXPECT_EQ(e.where().field, "words[0].start");
    EXPECT_EQ(e.message(),
              "duplicate key \"start\" (first at line 3, column 19): a key may appear only once in an object");
  }
}

TEST(JsonUtilTest, DuplicateKeysSpelledWithEscapesAreStillDuplicates) {
  EXPECT_THROW(ParseJsonText(R"({"a": 1, "\u0061": 2})", "f.json", "x"), Error);
  EXPECT_THROW(ParseJsonText(R"({"o": {"k": 1}, "p": [{"k": 1, "k": 2}]})", "f.json", "x"), Error);
}

TEST(JsonUtilTest, SameKeyInDifferentObjectsIsFine) {
  const auto doc = ParseJsonText(R"([{"k": 1}, {"k": 2, "o": {"k": 3}}, "k", {"\"k": 4, "k": 5}])", "f.json", "x");
  EXPECT_EQ(doc[1]["o"]["k"], 3);
  EXPECT_EQ(doc[3]["k"], 5);
  // a string value equal to a key is not a key
  EXPECT_NO_THROW(ParseJsonText(R"({"k": "k", "j": "k"})", "f.json", "x"));
  EXPECT_NO_THROW(ParseJsonText("\xEF\xBB\xBF{\"k\": 1}", "f.json", "x"));
}

TEST(JsonUtilTest, ANulByteIsRefusedNotTheEndOfTheText) {
  // nlohmann stops at a NUL: "{...}\0 garbage" parsed as the object before it (found by tests/fuzz timeline)
  const std::string text = std::string("{\"k\": 1}\n") + '\0' + "]]";
  try {
    ParseJsonText(text, "t.json", "x");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 1);
    EXPECT_EQ(e.message(), "invalid JSON: a NUL byte (JSON text holds none; is the file binary, or UTF-16?)");
  }
}

TEST(JsonUtilTest, JsonLinesErrorsAreOnTheFileLine) {
  try {
    ParseJsonLine(R"({"id": "a", "id": "b"})", "items.jsonl", 7, "batch.manifest");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 7);
    EXPECT_EQ(e.where().column, 13);
    EXPECT_EQ(e.message(), "duplicate key \"id\" (first at column 2): a key may appear only once in an object");
  }
  try {
    ParseJsonLine("{nope", "items.jsonl", 4, "batch.manifest");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(std::string(e.what()).find("json.exception"), std::string::npos) << e.what();
  }
}

TEST(JsonUtilTest, NumberOverflowIsAnErrorWithTheLine) {
  EXPECT_EQ(ErrorWhat([] { ParseJsonText("{\n \"start_ms\": 1e999}", "t.json", "timings.json"); }),
            "[gesture.timings.json] t.json:2:14: number 1e999 is out of range (it does not fit a double)");
  EXPECT_EQ(ErrorWhat([] { ParseJsonText("[-1e400]", "t.json", "timings.json"); }),
            "[gesture.timings.json] t.json:1:2: number -1e400 is out of range (it does not fit a double)");
  EXPECT_EQ(ParseJsonText("{\"a\": 1e308}", "t.json", "x")["a"].get<double>(), 1e308);
}

TEST(JsonUtilTest, IntegersAreRangeCheckedNotWrapped) {
  const Location at{.file = "c.json", .field = "n"};
  EXPECT_EQ(JsonInt(nlohmann::json(8), 1, 65536, "model.config", at), 8);
  EXPECT_EQ(ErrorWhat([&] { JsonInt(nlohmann::json::parse("4294967304"), 1, 65536, "model.config", at); }),
            "[gesture.model.config] c.json: n: expected an integer in [1, 65536], got 4294967304");
  EXPECT_EQ(ErrorWhat([&] { JsonInt(nlohmann::json::parse("18446744073709551615"), 1, 65536, "model.config", at); }),
            "[gesture.model.config] c.json: n: expected an integer in [1, 65536], got 18446744073709551615");
  EXPECT_EQ(ErrorWhat([&] { JsonInt(nlohmann::json(-3), 1, 65536, "model.config", at); }),
            "[gesture.model.config] c.json: n: expected an integer in [1, 65536], got -3");
  // parsed text "0" is an unsigned JSON integer: the minimum still applies
  EXPECT_EQ(ErrorWhat([&] { JsonInt(nlohmann::json::parse("0"), 1, 65536, "model.config", at); }),
            "[gesture.model.config] c.json: n: expected an integer in [1, 65536], got 0");
  EXPECT_EQ(JsonInt(nlohmann::json::parse("0"), 0, 65536, "model.config", at), 0);
  EXPECT_EQ(ErrorWhat([&] { JsonInt(nlohmann::json(2.5), 1, 65536, "model.config", at); }),
            "[gesture.model.config] c.json: n: expected an integer in [1, 65536], got 2.5");
  EXPECT_EQ(ErrorWhat([&] { JsonInt(nlohmann::json("8"), 1, 65536, "model.config", at); }),
            "[gesture.model.config] c.json: n: expected an integer in [1, 65536], got string");
}

TEST(JsonUtilTest, NumbersAreFiniteAndInRange) {
  const Location at{.file = "p.json", .field = "d"};
  EXPECT_EQ(JsonNumber(nlohmann::json(2.5), 0, 600, "pose.duration", at), 2.5);
  EXPECT_EQ(ErrorWhat([&] { JsonNumber(nlohmann::json(1e9), 0, 600, "pose.duration", at); }),
            "[gesture.pose.duration] p.json: d: expected a number in [0, 600], got 1e+09");
  EXPECT_EQ(ErrorWhat([&] { JsonNumber(nlohmann::json(true), 0, 600, "pose.duration", at); }),
            "[gesture.pose.duration] p.json: d: expected a number in [0, 600], got boolean");
}

}  // namespace
}  // namespace gesture
