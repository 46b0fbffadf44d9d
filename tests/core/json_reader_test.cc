// Typed JSON field access: every error names file and field with the reader's id.
#include "core/json_reader.h"

#include <gtest/gtest.h>

#include <functional>

namespace gesture {
namespace {

using nlohmann::json;

std::string ErrorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "x.input");
    return e.what();
  }
  return "(no error)";
}

TEST(JsonReaderTest, ReadsTypedFields) {
  const JsonReader r("f.json", "x.input");
  const json doc = {{"n", 2.5}, {"i", 3}, {"s", "a"}, {"b", true}, {"o", {{"k", 1}}}, {"a", {1, 2}}, {"z", nullptr}};
  EXPECT_DOUBLE_EQ(r.Number(doc, "n", ""), 2.5);
  EXPECT_EQ(r.Integer(doc, "i", ""), 3);
  EXPECT_EQ(r.String(doc, "s", ""), "a");
  EXPECT_TRUE(r.Bool(doc, "b", ""));
  EXPECT_EQ(r.Object(doc, "o", "").size(), 1u);
  EXPECT_EQ(r.Array(doc, "a", "").size(), 2u);
  EXPECT_FALSE(r.OptionalNumber(doc, "z", "").has_value());
  EXPECT_FALSE(r.OptionalNumber(doc, "absent", "").has_value());
  EXPECT_EQ(r.OptionalString(doc, "z", ""), "");
  EXPECT_EQ(r.Find(doc, "z"), nullptr);
  EXPECT_EQ(r.Find(json::array(), "n"), nullptr);
}

TEST(JsonReaderTest, ErrorsNameFileAndField) {
  const JsonReader r("f.json", "x.input");
  const json doc = {{"g", {{{"t", "soon"}, {"i", 2.5}, {"big", 4294967296LL}}}}};
  const json& g = doc["g"][0];
  EXPECT_EQ(ErrorOf([&] { r.Number(g, "t", "g[0]"); }),
            "[gesture.x.input] f.json: g[0].t: expected a number, got string");
  EXPECT_EQ(ErrorOf([&] { r.Number(g, "u", "g[0]"); }), "[gesture.x.input] f.json: g[0].u: required field is missing");
  EXPECT_EQ(ErrorOf([&] { r.Integer(g, "i", "g[0]"); }),
            "[gesture.x.input] f.json: g[0].i: expected an integer, got number");
  EXPECT_NE(ErrorOf([&] { r.Integer(g, "big", "g[0]"); }).find("g[0].big: expected an integer in"), std::string::npos);
  EXPECT_EQ(ErrorOf([&] { r.String(g, "i", "g[0]"); }),
            "[gesture.x.input] f.json: g[0].i: expected a string, got number");
  EXPECT_EQ(ErrorOf([&] { r.Bool(g, "t", "g[0]"); }),
            "[gesture.x.input] f.json: g[0].t: expected true or false, got string");
  EXPECT_EQ(ErrorOf([&] {
              r.Array(doc, "g", "")[0].at("t");
              r.Object(doc, "g", "");
            }),
            "[gesture.x.input] f.json: g: expected an object, got array");
  EXPECT_EQ(ErrorOf([&] { r.Get(json::array(), "k", "top"); }),
            "[gesture.x.input] f.json: top: expected an object, got array");
}

}  // namespace
}  // namespace gesture
