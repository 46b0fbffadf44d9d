#include "animation/clip.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"

namespace gesture::animation {
namespace {

using nlohmann::json;

json GoodClip() {
  return json::parse(R"({
    "format": "gesture-clip/1", "name": "nod", "duration_s": 1.0, "stroke_joint": "neck_pitch",
    "sync": {"start": 0.0, "ready": 0.2, "stroke": 0.4, "relax": 0.6, "end": 1.0},
    "tracks": [{"joint": "neck_pitch", "keys": [
      {"time_s": 0.0, "value": 0.0, "interpolation": "cubic"},
      {"time_s": 0.4, "value": 0.3, "interpolation": "cubic"},
      {"time_s": 1.0, "value": 0.0}]}],
    "eyes": [{"time_s": 0.0, "rgb": [0, 0, 0]}, {"time_s": 1.0, "left": [1, 0, 0], "right": [0, 0, 1]}],
    "metadata": {"emotion": "happiness", "intensity_bin": "high", "author": "test", "notes": "n"}
  })");
}

std::string ErrorOf(const json& doc) {
  try {
    ParseClip(doc, "c.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ClipTest, ParsesAllFields) {
  Clip clip = ParseClip(GoodClip(), "c.json");
  EXPECT_EQ(clip.name(), "nod");
  EXPECT_EQ(clip.source(), "c.json");
  EXPECT_DOUBLE_EQ(clip.duration_s(), 1.0);
  EXPECT_FALSE(clip.loop());
  EXPECT_DOUBLE_EQ(clip.sync().stroke, 0.4);
  ASSERT_EQ(clip.tracks().size(), 1u);
  EXPECT_EQ(clip.tracks()[0].keys[2].interpolation, Interpolation::kLinear);  // default
  EXPECT_EQ(clip.metadata().emotion, "joy");                                  // canonical name
  EXPECT_EQ(clip.metadata().intensity_bin, "high");
  EXPECT_EQ(clip.TrackIndex("neck_pitch"), 0);
  EXPECT_EQ(clip.TrackIndex("base_yaw"), -1);
}

TEST(ClipTest, LinearAndStepSampling) {
  Track t{"j", {{0.0, 0.0, Interpolation::kLinear}, {1.0, 1.0, Interpolation::kStep}, {2.0, 3.0}}, {}};
  ComputeTangents(t);
  EXPECT_DOUBLE_EQ(t.ValueAt(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(t.ValueAt(0.25), 0.25);
  EXPECT_DOUBLE_EQ(t.VelocityAt(0.25), 1.0);
  EXPECT_DOUBLE_EQ(t.ValueAt(1.5), 1.0);  // step holds
  EXPECT_DOUBLE_EQ(t.ValueAt(2.0), 3.0);
  EXPECT_DOUBLE_EQ(t.ValueAt(5.0), 3.0);
}

TEST(ClipTest, CubicHasZeroEndSlopesAndPeaksAtExtremumKey) {
  Track t{"j", {{0.0, 0.0, Interpolation::kCubic}, {0.4, 0.3, Interpolation::kCubic}, {1.0, 0.0}}, {}};
  ComputeTangents(t);
  EXPECT_DOUBLE_EQ(t.VelocityAt(0.0), 0.0);
  EXPECT_NEAR(t.VelocityAt(0.4), 0.0, 1e-12);  // extremum: zero tangent
  EXPECT_NEAR(t.VelocityAt(0.999999), 0.0, 1e-4);
  for (double x = 0; x <= 1.0; x += 0.001) EXPECT_LE(t.ValueAt(x), 0.3 + 1e-12);
  // Hermite 0 -> 0.3 over 0.4 s with zero slopes: midpoint is the average, peak speed 1.5 * 0.3 / 0.4.
  EXPECT_NEAR(t.ValueAt(0.2), 0.15, 1e-12);
  EXPECT_NEAR(t.VelocityAt(0.2), 1.5 * 0.3 / 0.4, 1e-12);
}

TEST(ClipTest, CubicVelocityMatchesFiniteDifference) {
  Track t{"j",
          {{0.0, 0.0, Interpolation::kCubic},
           {0.3, 0.1, Interpolation::kCubic},
           {0.5, 0.4, Interpolation::kCubic},
           {0.9, 0.45, Interpolation::kCubic},
           {1.4, 0.0}},
          {}};
  ComputeTangents(t);
  const double h = 1e-6;
  for (double x = 0.01; x < 1.39; x += 0.0137)
    EXPECT_NEAR(t.VelocityAt(x), (t.ValueAt(x + h) - t.ValueAt(x - h)) / (2 * h), 1e-5) << "at " << x;
}

TEST(ClipTest, MonotoneKeysGiveMonotoneCurve) {
  // Catmull-Rom alone overshoots here (a small step after a large one); the Fritsch-Carlson limit prevents it.
  Track t{"j",
          {{0.0, 0.0, Interpolation::kCubic},
           {0.8, 0.45, Interpolation::kCubic},
           {1.5, 0.42, Interpolation::kCubic},
           {2.4, 0.0}},
          {}};
  ComputeTangents(t);
  for (double x = 0.8; x < 2.4; x += 0.001) EXPECT_LE(t.VelocityAt(x), 1e-12) << "at " << x;
}

TEST(ClipTest, EyeColoursInterpolatePerEye) {
  Clip clip = ParseClip(GoodClip(), "c.json");
  auto e = clip.EyesAt(0.5);
  ASSERT_TRUE(e.has_value());
  EXPECT_DOUBLE_EQ(e->left.r, 0.5);
  EXPECT_DOUBLE_EQ(e->left.b, 0.0);
  EXPECT_DOUBLE_EQ(e->right.b, 0.5);
  ClipSample s = clip.Sample(0.4);
  ASSERT_EQ(s.values.size(), 1u);
  EXPECT_DOUBLE_EQ(s.values[0], 0.3);
  EXPECT_TRUE(s.eyes.has_value());
}

TEST(ClipTest, LoopingClipsWrap) {
  json doc = GoodClip();
  doc["loop"] = true;
  Clip clip = ParseClip(doc, "c.json");
  EXPECT_DOUBLE_EQ(clip.Sample(2.4).values[0], clip.Sample(0.4).values[0]);
  EXPECT_DOUBLE_EQ(clip.Sample(-0.6).values[0], clip.Sample(0.4).values[0]);
  doc["loop"] = false;
  EXPECT_DOUBLE_EQ(ParseClip(doc, "c.json").Sample(2.4).values[0], 0.0);  // clamps to the end
}

TEST(ClipTest, RoundTripsThroughJson) {
  Clip a = ParseClip(GoodClip(), "c.json");
  Clip b = ParseClip(ClipToJson(a), "c.json");
  EXPECT_EQ(ClipToJson(a), ClipToJson(b));
  for (double x = 0; x <= 1.0; x += 0.05) EXPECT_DOUBLE_EQ(a.Sample(x).values[0], b.Sample(x).values[0]);
}

TEST(ClipTest, StructureErrorsNameTheField) {
  json d = GoodClip();
  d["tracks"][0]["keys"][1]["value"] = "high";
  EXPECT_EQ(ErrorOf(d), "[gesture.clip.type] c.json: tracks[0].keys[1].value: expected a number, got string");
  d = GoodClip();
  d["tracks"][0]["keys"][1]["time_s"] = 0.0;
  EXPECT_EQ(ErrorOf(d),
            "[gesture.clip.order] c.json: tracks[0].keys[1].time_s: key times must increase strictly; 0 after 0");
  d = GoodClip();
  d["sync"]["relax"] = 0.3;
  EXPECT_EQ(ErrorOf(d),
            "[gesture.clip.order] c.json: sync.relax: sync points must be ordered start <= ready <= stroke <= "
            "relax <= end; relax 0.3 < stroke 0.4");
  d = GoodClip();
  d["tracks"][0]["keys"][0]["interp"] = "cubic";
  EXPECT_EQ(ErrorOf(d),
            "[gesture.clip.unknown_field] c.json: tracks[0].keys[0].interp: unknown field (expected one of: "
            "time_s, value, interpolation)");
  d = GoodClip();
  d["tracks"][0]["keys"][0]["interpolation"] = "bezier";
  EXPECT_EQ(ErrorOf(d),
            "[gesture.clip.value] c.json: tracks[0].keys[0].interpolation: unknown interpolation 'bezier' "
            "(expected linear, cubic or step)");
  d = GoodClip();
  d["stroke_joint"] = "base_yaw";
  EXPECT_EQ(ErrorOf(d), "[gesture.clip.value] c.json: stroke_joint: stroke joint 'base_yaw' has no track in this clip");
  d = GoodClip();
  d["tracks"].push_back(d["tracks"][0]);
  EXPECT_EQ(ErrorOf(d),
            "[gesture.clip.duplicate_track] c.json: tracks[1].joint: joint 'neck_pitch' has more than one track");
  d = GoodClip();
  d["eyes"][0]["rgb"] = json::array({0, 2, 0});
  EXPECT_EQ(ErrorOf(d), "[gesture.clip.value] c.json: eyes[0].rgb[1]: colour component 2 outside 0..1");
  d = GoodClip();
  d["metadata"]["emotion"] = "glee";
  EXPECT_EQ(ErrorOf(d),
            "[gesture.clip.value] c.json: metadata.emotion: unknown emotion 'glee'; expected one of neutral, joy, "
            "sadness, anger, fear, surprise, disgust, contempt (happiness = joy)");
}

TEST(ClipTest, AmplitudeParsesRoundTripsAndIsChecked) {
  json d = GoodClip();
  d["amplitude"] = {{"at_bin_min", 0.85}, {"at_bin_max", 1.15}};
  const Clip clip = ParseClip(d, "c.json");
  ASSERT_TRUE(clip.amplitude());
  EXPECT_DOUBLE_EQ(clip.amplitude()->at_bin_min, 0.85);
  EXPECT_DOUBLE_EQ(clip.MaxAmplitudeScale(), 1.15);
  EXPECT_EQ(ClipToJson(clip)["amplitude"], d["amplitude"]);
  EXPECT_FALSE(ParseClip(GoodClip(), "c.json").amplitude());
  EXPECT_DOUBLE_EQ(ParseClip(GoodClip(), "c.json").MaxAmplitudeScale(), 1.0);
  EXPECT_FALSE(ClipToJson(ParseClip(GoodClip(), "c.json")).contains("amplitude"));

  d["amplitude"]["at_bin_min"] = 0.0;
  EXPECT_EQ(ErrorOf(d), "[gesture.clip.value] c.json: amplitude.at_bin_min: amplitude scale 0 must be > 0");
  d["amplitude"]["at_bin_min"] = 1.2;
  EXPECT_EQ(ErrorOf(d),
            "[gesture.clip.order] c.json: amplitude.at_bin_max: at_bin_max 1.15 is below at_bin_min 1.2 (a stronger "
            "intensity must not give a smaller motion)");
  d["amplitude"] = {{"at_bin_min", 0.9}};
  EXPECT_EQ(ErrorOf(d), "[gesture.clip.missing_field] c.json: amplitude.at_bin_max: required field is missing");
  d["amplitude"] = {{"at_bin_min", 0.9}, {"at_bin_max", "big"}};
  EXPECT_EQ(ErrorOf(d), "[gesture.clip.type] c.json: amplitude.at_bin_max: expected a number, got string");
  d["amplitude"] = {{"at_bin_min", 0.9}, {"at_bin_max", 1.1}, {"at_bin_mid", 1.0}};
  EXPECT_EQ(ErrorOf(d),
            "[gesture.clip.unknown_field] c.json: amplitude.at_bin_mid: unknown field (expected one of: at_bin_min, "
            "at_bin_max)");
  d["amplitude"] = 1.1;
  EXPECT_EQ(ErrorOf(d), "[gesture.clip.type] c.json: amplitude: expected an object, got number");
  d["amplitude"] = {{"at_bin_min", 0.9}, {"at_bin_max", 1.1}};
  d["loop"] = true;
  EXPECT_EQ(ErrorOf(d),
            "[gesture.clip.value] c.json: amplitude: a looping clip (the idle layer) is not scaled; remove "
            "\"amplitude\"");
}

TEST(ClipTest, InvalidJsonReportsLine) {
  try {
    ParseClipText("{\n  \"name\": \"x\",\n  oops\n}", "bad.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "clip.parse");
    EXPECT_EQ(e.where().file, "bad.json");
    EXPECT_EQ(e.where().line, 3);
  }
}

// Found by tests/fuzz/clip_fuzz.cc: a number too large for a double escaped as nlohmann's out_of_range.406.
TEST(ClipTest, NumberOverflowIsAParseErrorWithLine) {
  try {
    ParseClipText("{\n  \"name\": \"x\",\n  \"duration_s\": 7E7777\n}", "big.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "clip.parse");
    EXPECT_EQ(e.where().file, "big.json");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_NE(e.message().find("7E7777"), std::string::npos) << e.what();
  }
}

// The shipped JSON Schema is the documented contract; these checks keep the C++ loader in agreement with it.
class SchemaAgreementTest : public ::testing::Test {
 protected:
  json schema = json::parse(ReadFile(std::string(GESTURE_SOURCE_ROOT) + "/animations/clip.schema.json"));
};

TEST_F(SchemaAgreementTest, EveryRequiredFieldIsRequired) {
  struct Level {
    json required;
    std::string path;  // where in GoodClip() the object sits
  };
  const json& p = schema["properties"];
  std::vector<Level> levels = {{schema["required"], ""},
                               {p["sync"]["required"], "/sync"},
                               {p["tracks"]["items"]["required"], "/tracks/0"},
                               {p["tracks"]["items"]["properties"]["keys"]["items"]["required"], "/tracks/0/keys/0"}};
  int checked = 0;
  for (const auto& level : levels) {
    for (const auto& name : level.required) {
      json d = GoodClip();
      d[json::json_pointer(level.path)].erase(name.get<std::string>());
      std::string field = level.path.empty() ? "" : level.path.substr(1);
      for (auto& c : field) c = c == '/' ? '.' : c;
      // "/tracks/0" -> "tracks[0]"
      std::string dotted;
      for (size_t i = 0; i < field.size(); ++i) {
        if (field[i] == '.' && i + 1 < field.size() && isdigit(static_cast<unsigned char>(field[i + 1]))) {
          size_t j = i + 1;
          while (j < field.size() && isdigit(static_cast<unsigned char>(field[j]))) ++j;
          dotted.append("[").append(field, i + 1, j - i - 1).append("]");
          i = j - 1;
        } else {
          dotted += field[i];
        }
      }
      const std::string expected_field = (dotted.empty() ? "" : dotted + ".") + name.get<std::string>();
      EXPECT_EQ(ErrorOf(d), "[gesture.clip.missing_field] c.json: " + expected_field + ": required field is missing");
      ++checked;
    }
  }
  EXPECT_EQ(checked, 7 + 5 + 2 + 2);
}

TEST_F(SchemaAgreementTest, InterpolationEnumMatches) {
  for (const auto& name : schema["$defs"]["interpolation"]["enum"]) {
    json d = GoodClip();
    d["tracks"][0]["keys"][0]["interpolation"] = name;
    EXPECT_NO_THROW(ParseClip(d, "c.json")) << name;
  }
  EXPECT_EQ(schema["$defs"]["interpolation"]["enum"].size(), 3u);
}

TEST_F(SchemaAgreementTest, UnknownFieldsAreRejectedWhereTheSchemaForbidsThem) {
  EXPECT_EQ(schema["additionalProperties"], false);
  for (const char* path : {"", "/sync", "/tracks/0", "/tracks/0/keys/0", "/eyes/0", "/metadata", "/amplitude"}) {
    json d = GoodClip();
    d["amplitude"] = {{"at_bin_min", 0.9}, {"at_bin_max", 1.1}};
    d[json::json_pointer(path)]["extra"] = 1;
    EXPECT_NE(ErrorOf(d).find("[gesture.clip.unknown_field]"), std::string::npos) << path << ": " << ErrorOf(d);
  }
  // ...and every property the schema allows is accepted by the loader.
  json d = GoodClip();
  d["$schema"] = "clip.schema.json";
  d["loop"] = false;
  d["amplitude"] = {{"at_bin_min", 0.9}, {"at_bin_max", 1.1}};
  EXPECT_NO_THROW(ParseClip(d, "c.json"));
  for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it)
    EXPECT_TRUE(d.contains(it.key()) || it.key() == "loop") << it.key();
}

// Issue 10: a duration_s of 1e308 passed `gesture lint` but failed `render`; the parser, which both use, now
// refuses clips longer than kMaxClipDurationS.
TEST(ClipTest, DurationAboveTheMaximumIsRefusedByTheParser) {
  json d = GoodClip();
  d["duration_s"] = 1e308;
  EXPECT_EQ(ErrorOf(d), "[gesture.clip.value] c.json: duration_s: duration 1e+308 must be > 0 and at most 60 s");
  d["duration_s"] = 60.0;
  EXPECT_DOUBLE_EQ(ParseClip(d, "c.json").duration_s(), 60.0);
}

}  // namespace
}  // namespace gesture::animation
