// timeline.json read back: the fields the review page joins with timing.json, optional ones, and errors that
// name file and field.
#include "report/timeline_file.h"

#include <gtest/gtest.h>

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
