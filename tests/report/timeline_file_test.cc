// timeline.json read back: the fields the review page joins with timing.json, optional ones, and errors that
// name file and field.
#include "report/timeline_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "support/temp_dir.h"

namespace gesture::report {
namespace {

using nlohmann::json;

json Timeline() {
  return {{"format", "gesture-timeline/1"},
          {"emotion", "joy"},
          {"library", "animations/library.json"},
          {"audio_end_ms", 2400.0},
          {"words",
           {{{"index", 0}, {"text", "the"}, {"start_ms", 100.0}, {"end_ms", 250.0}, {"gesture", nullptr}},
            {{"index", 1}, {"text", "wave"}, {"start_ms", 260.0}, {"end_ms", 700.0}, {"gesture", "joy_high"}}}},
          {"gestures",
           {{{"word", "wave"},
             {"word_index", 1},
             {"word_onset_ms", 260.0},
             {"clip", "joy_high"},
             {"bin", "high"},
             {"intensity", 0.9},
             {"start_ms", 0.0},
             {"planned_stroke_ms", 180.0},
             {"end_ms", 1200.0},
             {"adjustment", "shifted_to_start"}}}},
          {"dropped",
           {{{"word", "the"},
             {"word_index", 0},
             {"word_onset_ms", 100.0},
             {"intensity", 0.2},
             {"clip", "joy_low"},
             {"reason_id", "overlap"},
             {"reason", "overlaps 'wave'"}}}}};
}

// The beat layer's keys as schedule/export.cc writes them: a beat on a word and one in a pause.
json WithBeats() {
  json doc = Timeline();
  doc["beat_layer"] = {{"lag_ms", 83.0}, {"suppressed", 2}};
  doc["beats"] = {{{"time_ms", 310.5},
                   {"commanded_ms", 227.5},
                   {"amplitude", 0.052},
                   {"joint", "neck_pitch"},
                   {"joints", {{"neck_pitch", 0.052}, {"neck_roll", 0.026}}},
                   {"strength", 0.348},
                   {"source", "onset"},
                   {"word_index", 1}},
                  {{"time_ms", 900.0},
                   {"commanded_ms", 817.0},
                   {"amplitude", -0.03},
                   {"joint", "neck_pitch"},
                   {"joints", {{"neck_pitch", -0.03}, {"neck_roll", -0.015}}},
                   {"strength", 1.0},
                   {"source", "word"},
                   {"word_index", -1}}};
  return doc;
}

std::string ErrorOf(const json& doc) {
  try {
    TimelineFileFromJson(doc, "r/timeline.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "report.input");
    return e.what();
  }
  return "(no error)";
}

TEST(TimelineFileTest, ReadsTheReadBackFields) {
  const TimelineFile t = ParseTimelineFile(Timeline().dump(2), "timeline.json");
  EXPECT_EQ(t.emotion, "joy");
  EXPECT_EQ(t.library, "animations/library.json");
  EXPECT_DOUBLE_EQ(t.audio_end_ms, 2400.0);
  ASSERT_EQ(t.words.size(), 2u);
  EXPECT_EQ(t.words[1].text, "wave");
  EXPECT_DOUBLE_EQ(t.words[1].end_ms, 700.0);
  ASSERT_EQ(t.gestures.size(), 1u);
  const TimelineGesture& g = t.gestures[0];
  EXPECT_EQ(g.clip, "joy_high");
  EXPECT_EQ(g.bin, "high");
  EXPECT_DOUBLE_EQ(g.intensity, 0.9);
  EXPECT_EQ(g.adjustment, "shifted_to_start");
  EXPECT_DOUBLE_EQ(g.planned_stroke_ms, 180.0);
  ASSERT_EQ(t.dropped.size(), 1u);
  EXPECT_EQ(t.dropped[0].reason_id, "overlap");
}

TEST(TimelineFileTest, OptionalFieldsMayBeAbsent) {
  json doc = Timeline();
  doc.erase("library");
  doc.erase("dropped");
  for (const char* key : {"bin", "intensity", "adjustment"}) doc["gestures"][0].erase(key);
  const TimelineFile t = TimelineFileFromJson(doc, "timeline.json");
  EXPECT_EQ(t.library, "");
  EXPECT_TRUE(t.dropped.empty());
  EXPECT_EQ(t.gestures[0].bin, "");
  EXPECT_DOUBLE_EQ(t.gestures[0].intensity, 0.0);
}

// A remapped clip's gesture says what the clip was authored for; every other gesture has no such key.
TEST(TimelineFileTest, ReadsWhatARemappedClipWasAuthoredFor) {
  json doc = Timeline();
  EXPECT_FALSE(TimelineFileFromJson(doc, "timeline.json").gestures[0].authored_for.has_value());
  doc["gestures"][0]["bin"] = "mid";
  doc["gestures"][0]["authored_for"] = {{"emotion", "joy"}, {"bin", "high"}};
  const TimelineFile t = TimelineFileFromJson(doc, "timeline.json");
  ASSERT_TRUE(t.gestures[0].authored_for.has_value());
  EXPECT_EQ(t.gestures[0].authored_for->emotion, "joy");
  EXPECT_EQ(t.gestures[0].authored_for->bin, "high");
  doc["gestures"][0]["authored_for"] = {{"emotion", "joy"}};
  EXPECT_EQ(ErrorOf(doc),
            "[gesture.report.input] r/timeline.json: gestures[0].authored_for.bin: required field is missing");
  doc["gestures"][0]["authored_for"] = {{"emotion", ""}, {"bin", "high"}};
  EXPECT_EQ(ErrorOf(doc),
            "[gesture.report.input] r/timeline.json: gestures[0].authored_for: expected a non-empty emotion and bin");
  doc["gestures"][0]["authored_for"] = "joy/high";
  EXPECT_EQ(ErrorOf(doc),
            "[gesture.report.input] r/timeline.json: gestures[0].authored_for: expected an object, got string");
}

TEST(TimelineFileTest, ErrorsNameFileAndField) {
  json doc = Timeline();
  doc["gestures"][0].erase("start_ms");
  EXPECT_EQ(ErrorOf(doc), "[gesture.report.input] r/timeline.json: gestures[0].start_ms: required field is missing");
  doc = Timeline();
  doc["words"][1]["text"] = 7;
  EXPECT_EQ(ErrorOf(doc), "[gesture.report.input] r/timeline.json: words[1].text: expected a string, got number");
  doc = Timeline();
  doc["dropped"] = "none";
  EXPECT_EQ(ErrorOf(doc), "[gesture.report.input] r/timeline.json: dropped: expected an array, got string");
  EXPECT_EQ(ErrorOf(json::array()),
            "[gesture.report.input] r/timeline.json: expected a timeline.json object with \"words\" and \"gestures\"");
  try {
    ParseTimelineFile("{\n\"words\": [,]}", "r/timeline.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 2);
  }
}

TEST(TimelineFileTest, ReadsTheBeatLayerBackFromAWrittenFile) {
  const std::string dir = gesture::testing::TempDir("report_timeline");
  gesture::testing::WriteBytes(dir + "/timeline.json", WithBeats().dump(2));
  const TimelineFile t = ReadTimelineFile(dir + "/timeline.json");
  ASSERT_TRUE(t.beat_layer.has_value());
  EXPECT_DOUBLE_EQ(t.beat_layer->lag_ms, 83.0);
  EXPECT_EQ(t.beat_layer->suppressed, 2);
  ASSERT_EQ(t.beats.size(), 2u);
  const TimelineBeat& b = t.beats[0];
  EXPECT_DOUBLE_EQ(b.time_ms, 310.5);
  EXPECT_DOUBLE_EQ(b.commanded_ms, 227.5);
  EXPECT_DOUBLE_EQ(b.amplitude, 0.052);
  EXPECT_EQ(b.joint, "neck_pitch");
  EXPECT_EQ(b.joints, (std::map<std::string, double>{{"neck_pitch", 0.052}, {"neck_roll", 0.026}}));
  EXPECT_DOUBLE_EQ(b.strength, 0.348);
  EXPECT_EQ(b.source, "onset");
  EXPECT_EQ(b.word_index, 1);
  EXPECT_DOUBLE_EQ(t.beats[1].amplitude, -0.03);
  EXPECT_EQ(t.beats[1].source, "word");
  EXPECT_EQ(t.beats[1].word_index, -1);  // in a pause
}

// The writer's own output (the export golden, tests/schedule/export_test.cc) reads back.
TEST(TimelineFileTest, ReadsTheExportGolden) {
  const TimelineFile t = ReadTimelineFile(std::string(GESTURE_TEST_DATA) + "/schedule/timeline.json");
  ASSERT_TRUE(t.beat_layer.has_value());
  EXPECT_DOUBLE_EQ(t.beat_layer->lag_ms, 40.0);
  EXPECT_EQ(t.beat_layer->suppressed, 1);
  ASSERT_EQ(t.beats.size(), 2u);
  EXPECT_DOUBLE_EQ(t.beats[0].time_ms, 250.0);
  EXPECT_DOUBLE_EQ(t.beats[0].commanded_ms, 210.0);
  EXPECT_DOUBLE_EQ(t.beats[1].amplitude, -0.0392);
  EXPECT_DOUBLE_EQ(t.beats[1].joints.at("neck_roll"), -0.0196);
  EXPECT_EQ(t.beats[0].source, "stress");
}

TEST(TimelineFileTest, FilesWithoutTheBeatLayerStillRead) {
  const TimelineFile before = TimelineFileFromJson(Timeline(), "timeline.json");  // written before the layer
  EXPECT_FALSE(before.beat_layer.has_value());
  EXPECT_TRUE(before.beats.empty());
  json off = Timeline();  // --no-beats, or no beat style for the emotion
  off["beat_layer"] = nullptr;
  off["beats"] = json::array();
  const TimelineFile t = TimelineFileFromJson(off, "timeline.json");
  EXPECT_FALSE(t.beat_layer.has_value());
  EXPECT_TRUE(t.beats.empty());
  EXPECT_EQ(t.gestures.size(), 1u);
}

TEST(TimelineFileTest, BadBeatValuesNameFileAndField) {
  struct Case {
    const char* field;  // of beats[1], or of beat_layer with "beat_layer."
    json value;
    const char* message;
  };
  const Case cases[] = {
      {"time_ms", -0.5, "beats[1].time_ms: expected a time >= 0"},
      {"time_ms", "900", "beats[1].time_ms: expected a number, got string"},
      {"commanded_ms", nullptr, "beats[1].commanded_ms: expected a number, got null"},
      {"amplitude", true, "beats[1].amplitude: expected a number, got boolean"},
      {"amplitude", std::numeric_limits<double>::infinity(), "beats[1].amplitude: expected a finite number"},
      {"time_ms", std::nan(""), "beats[1].time_ms: expected a finite number"},
      {"strength", 1.5, "beats[1].strength: expected a strength in [0, 1]"},
      {"strength", -0.01, "beats[1].strength: expected a strength in [0, 1]"},
      {"source", "clap", "beats[1].source: expected \"onset\", \"stress\" or \"word\", got \"clap\""},
      {"word_index", -2, "beats[1].word_index: expected a word index >= -1 (-1: in a pause)"},
      {"word_index", 1.5, "beats[1].word_index: expected an integer, got number"},
      {"joint", "", "beats[1].joint: expected a joint name, got an empty string"},
      {"joint", 3, "beats[1].joint: expected a string, got number"},
      {"joint", "neck_yaw", "beats[1].joints: has no value for the beat's joint \"neck_yaw\""},
      {"joints", json::array(), "beats[1].joints: expected an object, got array"},
      {"joints", {{"neck_pitch", "up"}}, "beats[1].joints.neck_pitch: expected a number, got string"},
      {"beat_layer.lag_ms", "83", "beat_layer.lag_ms: expected a number, got string"},
      {"beat_layer.suppressed", -1, "beat_layer.suppressed: expected a count >= 0"},
  };
  for (const Case& c : cases) {
    json doc = WithBeats();
    const std::string field = c.field;
    if (field.starts_with("beat_layer.")) doc["beat_layer"][field.substr(11)] = c.value;
    else doc["beats"][1][field] = c.value;
    EXPECT_EQ(ErrorOf(doc), "[gesture.report.input] r/timeline.json: " + std::string(c.message)) << c.field;
  }
  json doc = WithBeats();
  doc["beats"][0].erase("source");
  EXPECT_EQ(ErrorOf(doc), "[gesture.report.input] r/timeline.json: beats[0].source: required field is missing");
  doc = WithBeats();
  doc["beats"][0] = 5;
  EXPECT_EQ(ErrorOf(doc), "[gesture.report.input] r/timeline.json: beats[0]: expected an object, got number");
  doc = WithBeats();
  doc["beats"] = json::object();
  EXPECT_EQ(ErrorOf(doc), "[gesture.report.input] r/timeline.json: beats: expected an array, got object");
  doc = WithBeats();
  doc["beat_layer"] = 83.0;
  EXPECT_EQ(ErrorOf(doc), "[gesture.report.input] r/timeline.json: beat_layer: expected an object, got number");
  doc = WithBeats();
  doc["beat_layer"].erase("lag_ms");
  EXPECT_EQ(ErrorOf(doc), "[gesture.report.input] r/timeline.json: beat_layer.lag_ms: required field is missing");
}

TEST(TimelineFileTest, UnreadableFileIsAReadError) {
  const std::string dir = gesture::testing::TempDir("report_timeline");
  for (const std::string& path : {dir + "/missing.json", dir}) {
    try {
      ReadTimelineFile(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "report.read");
    }
  }
}

}  // namespace
}  // namespace gesture::report
