// timing.json read back: every field, the bands re-evaluated, and clear errors for broken files.
#include "golden/timing_file.h"

#include "golden/check.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "support/temp_dir.h"
#include "golden/test_timing.h"

namespace gesture::golden {
namespace {

using fixture::Gesture;
using fixture::ThreeGestures;

TEST(TimingFileTest, ReadsEveryField) {
  const TimingFile f = ParseTimingFile(ThreeGestures().dump(2), "t.json");
  ASSERT_EQ(f.gestures.size(), 3u);
  const GestureTiming& g = f.gestures[1];
  EXPECT_EQ(g.word, "wave");
  EXPECT_EQ(g.word_index, 2);
  EXPECT_EQ(g.clip, "joy_mid");
  EXPECT_EQ(g.stroke_joint, "neck_pitch");
  EXPECT_DOUBLE_EQ(g.word_onset_ms, 1000.0);
  EXPECT_DOUBLE_EQ(g.start_ms, 230.0);
  EXPECT_DOUBLE_EQ(g.planned_stroke_ms, 700.0);
  EXPECT_DOUBLE_EQ(g.sim_stroke_ms, 700.0);
  EXPECT_DOUBLE_EQ(g.delta_ms, -300.0);
  EXPECT_EQ(g.band, Band::kLenient);
  ASSERT_TRUE(g.frame_stroke_ms.has_value());
  EXPECT_DOUBLE_EQ(*g.frame_stroke_ms, 705.0);
  EXPECT_EQ(f.summary.gestures, 3);
  EXPECT_EQ(f.summary.tight, 2);
  EXPECT_DOUBLE_EQ(f.summary.frame_period_ms, 33.3);
  EXPECT_TRUE(f.summary.pass);
  EXPECT_DOUBLE_EQ(f.bands.tight_min_ms, -160.0);
  EXPECT_DOUBLE_EQ(f.bands.lenient_abs_ms, 500.0);
}

TEST(TimingFileTest, NullFrameStrokeOfANoVideoRender) {
  auto doc = ThreeGestures();
  doc["gestures"][0]["frame_stroke_ms"] = nullptr;
  doc["gestures"][0]["frame_delta_ms"] = nullptr;
  doc["summary"]["max_sim_frame_disagreement_ms"] = nullptr;
  const TimingFile f = ParseTimingFile(doc.dump(), "t.json");
  EXPECT_FALSE(f.gestures[0].frame_stroke_ms.has_value());
  EXPECT_FALSE(f.summary.max_sim_frame_disagreement_ms.has_value());
}

TEST(TimingFileTest, BandsFollowTheRule) {
  const BandLimits limits;
  EXPECT_EQ(Classify(0.0, limits), Band::kTight);
  EXPECT_EQ(Classify(-160.0, limits), Band::kTight);
  EXPECT_EQ(Classify(0.1, limits), Band::kLenient);
  EXPECT_EQ(Classify(-160.1, limits), Band::kLenient);
  EXPECT_EQ(Classify(500.0, limits), Band::kLenient);
  EXPECT_EQ(Classify(-500.1, limits), Band::kMiss);
  EXPECT_EQ(Classify(-100.0, {.tight_min_ms = -50.0, .tight_max_ms = 0.0, .lenient_abs_ms = 80.0}), Band::kMiss);
}

TEST(TimingFileTest, GesturesOutsideTheRequiredBand) {
  const TimingFile f = ParseTimingFile(ThreeGestures().dump(), "t.json");
  EXPECT_TRUE(GesturesOutsideBand(f, RequiredBand::kLenient).empty());
  EXPECT_EQ(GesturesOutsideBand(f, RequiredBand::kTight), std::vector<int>{1});
  EXPECT_EQ(ParseRequiredBand("tight"), RequiredBand::kTight);
  EXPECT_EQ(ParseRequiredBand("lenient"), RequiredBand::kLenient);
  EXPECT_THROW(ParseRequiredBand("miss"), Error);
}

TEST(TimingFileTest, UsesTheBandsTheFileRecords) {
  auto doc = ThreeGestures();
  // With a lenient band of 250 ms, the -300 ms gesture is a miss; the file must say so to be valid.
  doc["summary"]["bands"]["lenient_abs_ms"] = 250.0;
  doc["gestures"][1]["band"] = "miss";
  const TimingFile f = ParseTimingFile(doc.dump(), "t.json");
  EXPECT_EQ(GesturesOutsideBand(f, RequiredBand::kLenient), std::vector<int>{1});
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseTimingFile(text, "out/timing.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "check.input");
    return e.what();
  }
  return "(no error)";
}

TEST(TimingFileTest, ErrorsNameFileAndField) {
  auto doc = ThreeGestures();
  doc["gestures"][2].erase("sim_stroke_ms");
  EXPECT_EQ(ErrorOf(doc.dump()),
            "[gesture.check.input] out/timing.json: gestures[2].sim_stroke_ms: required field is missing");

  doc = ThreeGestures();
  doc["gestures"][0]["delta_ms"] = "soon";
  EXPECT_EQ(ErrorOf(doc.dump()),
            "[gesture.check.input] out/timing.json: gestures[0].delta_ms: expected a number, got string");

  doc = ThreeGestures();
  doc["gestures"][0]["band"] = "lenient";
  EXPECT_EQ(ErrorOf(doc.dump()),
            "[gesture.check.input] out/timing.json: gestures[0].band: recorded band \"lenient\" but delta_ms -80.0 "
            "is \"tight\" under summary.bands");

  doc = ThreeGestures();
  doc["gestures"][0]["band"] = "close";
  EXPECT_NE(ErrorOf(doc.dump()).find("gestures[0].band: expected \"tight\", \"lenient\" or \"miss\""),
            std::string::npos);

  doc = ThreeGestures();
  doc["summary"]["gestures"] = 4;
  EXPECT_EQ(ErrorOf(doc.dump()),
            "[gesture.check.input] out/timing.json: summary.gestures: says 4 gestures but \"gestures\" lists 3");

  doc = ThreeGestures();
  doc["summary"].erase("bands");
  EXPECT_EQ(ErrorOf(doc.dump()), "[gesture.check.input] out/timing.json: summary.bands: required field is missing");

  EXPECT_EQ(ErrorOf("[1, 2]"),
            "[gesture.check.input] out/timing.json: expected a timing.json object with \"gestures\" and \"summary\"");
  EXPECT_NE(ErrorOf("{\n\"gestures\": [\n,]}").find("out/timing.json:3:"), std::string::npos);
  // A number too large for a double names file and line, not the JSON library's exception text.
  const std::string overflow = ErrorOf("{\n\"gestures\": [],\n\"summary\": 1e999}");
  EXPECT_NE(overflow.find("out/timing.json:3:"), std::string::npos) << overflow;
  EXPECT_NE(overflow.find("1e999 is out of range"), std::string::npos) << overflow;
  EXPECT_EQ(overflow.find("json.exception"), std::string::npos) << overflow;
}

TEST(TimingFileTest, UnreadableFileIsAReadError) {
  const std::string dir = gesture::testing::TempDir("golden");
  const std::string paths[] = {dir + "/missing.json", dir};
  for (const std::string& path : paths) {
    try {
      ReadTimingFile(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "check.read");
      EXPECT_EQ(e.where().file, path);
    }
  }
  gesture::testing::WriteBytes(dir + "/timing.json", ThreeGestures().dump());
  EXPECT_EQ(ReadTimingFile(dir + "/timing.json").gestures.size(), 3u);
}

// Synchrony scores are optional: files written before them read with has_sync false; present ones are read,
// range-checked and printed by `gesture check` without affecting the verdict.
TEST(TimingFileTest, SyncScoresAreOptional) {
  const TimingFile old = ParseTimingFile(ThreeGestures().dump(2), "t.json");
  EXPECT_FALSE(old.summary.has_sync);
  EXPECT_FALSE(old.summary.beat_consistency.has_value());
  EXPECT_EQ(FormatSummary(old).find("sync:"), std::string::npos);

  nlohmann::json doc = ThreeGestures();
  doc["summary"]["beat_consistency"] = 0.512;
  doc["summary"]["beat_align"] = nullptr;
  doc["summary"]["sync_counts"] = {{"audio_onsets", 9}, {"bc_motion_beats", 14}, {"beat_align_motion_beats", 6},
                                   {"joints", 3}};
  const TimingFile f = ParseTimingFile(doc.dump(2), "t.json");
  EXPECT_TRUE(f.summary.has_sync);
  ASSERT_TRUE(f.summary.beat_consistency.has_value());
  EXPECT_DOUBLE_EQ(*f.summary.beat_consistency, 0.512);
  EXPECT_FALSE(f.summary.beat_align.has_value());
  EXPECT_EQ(f.summary.audio_onsets, 9);
  EXPECT_EQ(f.summary.bc_motion_beats, 14);
  EXPECT_EQ(f.summary.beat_align_motion_beats, 6);
  EXPECT_EQ(f.summary.sync_joints, 3);
  EXPECT_NE(FormatSummary(f).find("sync: beat consistency (BEAT/EMAGE BC) 0.512, BeatAlign (AIST++) n/a; 9 audio "
                                  "onsets, 14 joint beats over 3 joints, 6 kinetic beats (not judged)\n"),
            std::string::npos)
      << FormatSummary(f);
}

TEST(TimingFileTest, SyncScoreOutsideUnitRangeIsAnError) {
  nlohmann::json doc = ThreeGestures();
  doc["summary"]["beat_align"] = 1.5;
  try {
    ParseTimingFile(doc.dump(2), "t.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "check.input");
    EXPECT_EQ(e.where().field, "summary.beat_align");
  }
  doc = ThreeGestures();
  doc["summary"]["sync_counts"] = {{"audio_onsets", "nine"}};
  EXPECT_THROW(ParseTimingFile(doc.dump(2), "t.json"), Error);
}

}  // namespace
}  // namespace gesture::golden
