#include "schedule/export.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "test_library.h"

namespace gesture::schedule {
namespace {

using testing::Predictions;
using testing::ShippedLibrary;
using testing::Timings;
using testing::W;

// A short utterance that exercises every rule: "Hello" cannot stroke before 0 (dropped), "so" loses an overlap
// to the stronger "happy", "happy" is cut by "see", which settles before the audio end. Of its beat events, the
// one at 250 ms plays, the weaker one 150 ms later is too close to it, the one at 560 ms plays, and the one at
// 2200 ms lies inside "see"'s stroke window.
Timeline Demo() {
  const std::vector<W> words = {{"Hello", 50, 350, true, 0.3},
                                {"there", 350, 650},
                                {"I'm", 700, 900},
                                {"so", 950, 1150, true, 0.5},
                                {"happy", 1150, 1600, true, 0.9},
                                {"to", 1650, 1750},
                                {"see", 2300, 2550, true, 0.6},
                                {"you", 2550, 2900}};
  ScheduleParams params{.audio_end_ms = 3200};
  params.beat_events = {
      {250, 0.9, "stress", 0}, {400, 0.4, "onset", 1}, {560, 0.5, "onset", 1}, {2200, 1.0, "onset", 6}};
  params.beat_lag_ms = 40;
  return BuildTimeline(Predictions(words), Timings(words), Emotion::kJoy, ShippedLibrary(), params);
}

std::string Portable(std::string text) {
  const std::string root = GESTURE_SOURCE_ROOT;
  for (size_t p; (p = text.find(root)) != std::string::npos;) text.replace(p, root.size(), "<root>");
  return text;
}

// Compares with tests/data/schedule/<name>; GESTURE_UPDATE_GOLDENS=1 rewrites the golden instead.
void ExpectGolden(const std::string& name, const std::string& actual) {
  const std::string path = std::string(GESTURE_TEST_DATA) + "/schedule/" + name;
  if (const char* update = std::getenv("GESTURE_UPDATE_GOLDENS"); update && std::string(update) == "1") {
    WriteFileAtomic(path, actual);
    GTEST_SKIP() << "rewrote " << path;
  }
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " missing; run with GESTURE_UPDATE_GOLDENS=1";
  EXPECT_EQ(actual, ReadFile(path)) << "golden " << path << " differs";
}

TEST(ExportTest, DemoExercisesTheRules) {
  Timeline tl = Demo();
  ASSERT_EQ(tl.gestures().size(), 2u);
  EXPECT_EQ(tl.gestures()[0].word, "happy");
  EXPECT_EQ(tl.gestures()[0].adjustment, kAdjustCutByNext);
  EXPECT_EQ(tl.gestures()[1].word, "see");
  ASSERT_EQ(tl.dropped().size(), 2u);
  EXPECT_EQ(tl.dropped()[0].reason_id, kDropBeforeStart);
  // "so" cannot be blended into the stronger "happy" (docs/scheduling.md rule 5): its stroke would vanish.
  EXPECT_EQ(tl.dropped()[1].reason_id, kDropUnreachable);
}

TEST(ExportTest, JsonMatchesGolden) { ExpectGolden("timeline.json", Portable(TimelineToJsonText(Demo()))); }
TEST(ExportTest, BmlMatchesGolden) { ExpectGolden("timeline.bml", TimelineToBml(Demo())); }
TEST(ExportTest, WebVttMatchesGolden) { ExpectGolden("captions.vtt", TimelineToWebVtt(Demo())); }

TEST(ExportTest, JsonFieldsAreTheDocumentedOnes) {
  auto doc = TimelineToJson(Demo());
  EXPECT_EQ(doc["format"], "gesture-timeline/1");
  const auto& g = doc["gestures"][0];
  for (const char* key : {"word", "word_index", "word_onset_ms", "clip", "bin", "intensity", "start_ms",
                          "planned_stroke_ms", "end_ms", "fade_start_ms", "entry_ms", "full_weight_ms",
                          "coarticulated_from", "amplitude", "lead_ms", "adjustment", "sync_ms"})
    EXPECT_TRUE(g.contains(key)) << key;
  EXPECT_DOUBLE_EQ(g["planned_stroke_ms"].get<double>(), 1150.0 - 80.0);
  EXPECT_EQ(doc["words"].size(), 8u);
  EXPECT_EQ(doc["words"][4]["gesture"], "joy_high");
  EXPECT_TRUE(doc["words"][0]["gesture"].is_null());
}

// The shipped library with joy's mid bin playing joy_high, written to a temp folder with the shipped clips' paths.
animation::Library JoyMidPlaysJoyHigh() {
  namespace fs = std::filesystem;
  const std::string clips = std::string(GESTURE_SOURCE_ROOT) + "/animations/";
  nlohmann::json index = nlohmann::json::parse(ReadFile(clips + "library.json"));
  index["idle"] = clips + index["idle"].get<std::string>();
  for (auto& [emotion, bins] : index["clips"].items())
    for (auto& [bin, files] : bins.items())
      for (auto& file : files) file = clips + file.get<std::string>();
  index["clips"]["joy"]["mid"] = {clips + "joy_high.json"};
  const fs::path dir = fs::temp_directory_path() / ("gesture_export_remap_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  WriteFileAtomic((dir / "library.json").string(), index.dump(2));
  return animation::LoadLibrary((dir / "library.json").string(),
                                animation::LoadRobotLimits(std::string(GESTURE_TEST_DATA) + "/animation/robot.urdf"));
}

// A gesture that plays a remapped clip says what the clip was authored for; the others, as before, do not.
TEST(ExportTest, OnlyARemappedClipsGestureSaysWhatItWasAuthoredFor) {
  const animation::Library library = JoyMidPlaysJoyHigh();
  const std::vector<W> words = {
      {"a", 1000, 1200, true, 0.55}, {"b", 3000, 3200, true, 0.9}, {"c", 5000, 5200, true, 0.55}, {"d", 7000, 7200}};
  ScheduleParams params{.audio_end_ms = 9000};
  text::WordOverride mark;  // a clip= mark's clip of another emotion: not a remap of the mapping
  mark.word_index = 3;
  mark.word = "d";
  mark.action = text::GestureAction::kForce;
  mark.clip = "anger_high";
  params.overrides = {mark};
  const Timeline tl = BuildTimeline(Predictions(words), Timings(words), Emotion::kJoy, library, params);
  ASSERT_EQ(tl.gestures().size(), 4u);
  const nlohmann::ordered_json doc = TimelineToJson(tl);
  const auto& g = doc["gestures"];
  EXPECT_EQ(g[0]["clip"], "joy_high");
  EXPECT_EQ(g[0]["bin"], "mid");
  EXPECT_EQ(g[0]["authored_for"], (nlohmann::ordered_json{{"emotion", "joy"}, {"bin", "high"}}));
  EXPECT_EQ(g[1]["bin"], "high");
  EXPECT_FALSE(g[1].contains("authored_for")) << g[1].dump();
  EXPECT_EQ(g[2]["authored_for"]["bin"], "high");
  EXPECT_EQ(g[3]["clip"], "anger_high");
  EXPECT_FALSE(g[3].contains("authored_for")) << g[3].dump();
  // The key is the entry's last, after the ones every gesture has.
  EXPECT_EQ(g[0].items().begin().key(), "word");
  EXPECT_EQ(std::prev(g[0].end()).key(), "authored_for");
}

TEST(ExportTest, VttTimestamps) {
  EXPECT_EQ(VttTimestamp(0), "00:00:00.000");
  EXPECT_EQ(VttTimestamp(3723004.4), "01:02:03.004");
  EXPECT_EQ(VttTimestamp(-5), "00:00:00.000");
}

}  // namespace
}  // namespace gesture::schedule
