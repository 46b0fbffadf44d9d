#include "review/review_data.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "review_fixture.h"
#include "support/temp_dir.h"

namespace gesture::review {
namespace {

using testing::SmallRender;

TEST(ReviewDataTest, JoinsThePlanWithItsMeasurement) {
  const ReviewData data = ReviewDataFromJson(SmallRender(), {.mapping = "haru-basic", .video = "video.mp4"});
  EXPECT_EQ(data.text, "We climbed a <huge> & \"tall\" mountain");
  EXPECT_EQ(data.emotion, "joy");
  EXPECT_EQ(data.predictor, "lexical-baseline");
  EXPECT_EQ(data.mapping, "haru-basic");
  EXPECT_EQ(data.video, "video.mp4");
  EXPECT_DOUBLE_EQ(data.duration_ms, 3000.0);
  ASSERT_EQ(data.words.size(), 6u);
  ASSERT_EQ(data.gestures.size(), 3u);
  const ReviewGesture& g = data.gestures[1];
  EXPECT_EQ(g.word, "<huge>");
  EXPECT_EQ(g.clip, "joy_high");
  EXPECT_EQ(g.bin, "high");
  EXPECT_DOUBLE_EQ(g.planned_stroke_ms, 720.0);
  EXPECT_DOUBLE_EQ(*g.sim_stroke_ms, 950.0);
  EXPECT_DOUBLE_EQ(*g.frame_stroke_ms, 960.0);
  EXPECT_DOUBLE_EQ(*g.delta_ms, 150.0);
  EXPECT_EQ(g.band, "lenient");
  EXPECT_DOUBLE_EQ(g.ReviewStrokeMs(), 960.0);  // the frame stroke when frames were measured
  EXPECT_FALSE(data.gestures[2].frame_stroke_ms.has_value());
  EXPECT_DOUBLE_EQ(data.gestures[2].ReviewStrokeMs(), 2620.0);  // else the simulated one
  ASSERT_EQ(data.dropped.size(), 1u);
  EXPECT_EQ(data.dropped[0].reason_id, "overlap_weaker");
  EXPECT_EQ(data.summary.tight, 1);
  EXPECT_EQ(data.summary.miss, 1);
  EXPECT_FALSE(data.summary.pass);
  EXPECT_DOUBLE_EQ(data.bands.tight_min_ms, -160.0);
  EXPECT_DOUBLE_EQ(*data.summary.max_sim_frame_disagreement_ms, 10.0);
}

TEST(ReviewDataTest, CarriesTheBeatLayer) {
  const ReviewData data = ReviewDataFromJson(testing::SmallRenderWithBeats());
  ASSERT_TRUE(data.beat_layer.has_value());
  EXPECT_DOUBLE_EQ(data.beat_layer->lag_ms, 83.0);
  EXPECT_EQ(data.beat_layer->suppressed, 2);
  ASSERT_EQ(data.beats.size(), 3u);
  EXPECT_DOUBLE_EQ(data.beats[1].amplitude, -0.03);
  EXPECT_EQ(data.beats[1].word_index, -1);
  EXPECT_TRUE(data.HasBeatLane());
  ASSERT_TRUE(data.summary.sync.has_value());
  EXPECT_EQ(data.summary.sync->beats, 3);

  // a render without the layer (made before it, or --no-beats) has no beat lane; a layer without beats has one
  EXPECT_FALSE(ReviewDataFromJson(SmallRender()).HasBeatLane());
  RenderJson in = SmallRender();
  in.timeline["beat_layer"] = nullptr;
  in.timeline["beats"] = nlohmann::json::array();
  EXPECT_FALSE(ReviewDataFromJson(in).HasBeatLane());
  in.timeline["beat_layer"] = {{"lag_ms", 50.0}, {"suppressed", 4}};
  EXPECT_TRUE(ReviewDataFromJson(in).HasBeatLane());
}

TEST(ReviewDataTest, WithoutAMappingNameShowsTheLibraryPath) {
  EXPECT_EQ(ReviewDataFromJson(SmallRender()).mapping, "/x/animations/library.json");
}

TEST(ReviewDataTest, OverlappingGesturesGetTheirOwnLanes) {
  const ReviewData data = ReviewDataFromJson(SmallRender());
  EXPECT_EQ(data.gestures[0].lane, 0);
  EXPECT_EQ(data.gestures[1].lane, 1);  // starts at 500 ms, the first ends at 900 ms
  EXPECT_EQ(data.gestures[2].lane, 0);
  EXPECT_EQ(data.lanes, 2);

  std::vector<ReviewGesture> none;
  EXPECT_EQ(AssignLanes(none), 1);
}

TEST(ReviewDataTest, WordsWithAGestureAndTheWordOfAnIndex) {
  ReviewData data;
  for (int i : {0, 1, 2, 2, 4}) data.words.push_back({.index = i, .text = "w" + std::to_string(data.words.size())});
  for (int w : {4, 2, 9}) {
    ReviewGesture g;
    g.word_index = w;
    data.gestures.push_back(g);
  }
  EXPECT_EQ(WordsWithGesture(data), (std::vector<bool>{false, false, true, true, true}));
  const WordByIndex words(data.words);
  ASSERT_NE(words.Find(2), nullptr);
  EXPECT_EQ(words.Find(2)->text, "w2");  // the first word with that index, as a scan finds it
  EXPECT_EQ(words.Find(4)->text, "w4");
  EXPECT_EQ(words.Find(3), nullptr);
  EXPECT_EQ(words.Find(-1), nullptr);
}

TEST(ReviewDataTest, WithoutWordsAndPredictionTheTextComesFromTheTimeline) {
  RenderJson in = SmallRender();
  in.words = nullptr;
  in.prediction = nullptr;
  const ReviewData data = ReviewDataFromJson(in);
  EXPECT_EQ(data.text, "We climbed a <huge> tall mountain");
  EXPECT_EQ(data.predictor, "");
}

TEST(ReviewDataTest, AMissingFieldNamesFileAndField) {
  RenderJson in = SmallRender();
  in.timeline["gestures"][1].erase("planned_stroke_ms");
  try {
    ReviewDataFromJson(in);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "report.input");
    EXPECT_STREQ(e.what(),
                 "[gesture.report.input] timeline.json: gestures[1].planned_stroke_ms: required field is missing");
  }
  in = SmallRender();
  in.timing["summary"]["pass"] = "yes";
  try {
    ReviewDataFromJson(in);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "[gesture.report.input] timing.json: summary.pass: expected true or false, got string");
  }
}

TEST(ReviewDataTest, TimingsOfAnotherRenderAreRejected) {
  RenderJson in = SmallRender();
  in.timing["gestures"][2]["clip"] = "joy_high";
  try {
    ReviewDataFromJson(in);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "review.mismatch");
    EXPECT_EQ(e.where().field, "gestures[2]");
    EXPECT_NE(e.message().find("'joy_low' on word 5"), std::string::npos) << e.what();
  }
  in = SmallRender();
  in.timing["gestures"].erase(0);
  EXPECT_THROW(ReviewDataFromJson(in), Error);
}

TEST(ReviewDataTest, LoadsARenderFolder) {
  const std::string dir = gesture::testing::TempDir("review");
  const RenderJson in = SmallRender();
  gesture::testing::WriteBytes(dir + "/timeline.json", in.timeline.dump(2));
  gesture::testing::WriteBytes(dir + "/timing.json", in.timing.dump(2));
  gesture::testing::WriteBytes(dir + "/words.json", in.words.dump(2));
  ReviewData data = LoadRenderFolder(dir, {.mapping = "haru-basic"});
  EXPECT_EQ(data.video, "");  // no video.mp4 there
  EXPECT_EQ(data.predictor, "");
  EXPECT_EQ(data.gestures.size(), 3u);
  gesture::testing::WriteBytes(dir + "/video.mp4", "x");
  gesture::testing::WriteBytes(dir + "/prediction.json", in.prediction.dump());
  data = LoadRenderFolder(dir);
  EXPECT_EQ(data.video, "video.mp4");
  EXPECT_EQ(data.predictor, "lexical-baseline");
}

TEST(ReviewDataTest, BrokenOrMissingFilesAreClearErrors) {
  const std::string dir = gesture::testing::TempDir("review");
  try {
    LoadRenderFolder(dir);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "io.read");
    EXPECT_NE(std::string(e.what()).find("timeline.json"), std::string::npos) << e.what();
  }
  gesture::testing::WriteBytes(dir + "/timeline.json", "{\n  \"emotion\": \"joy\",\n  oops\n}\n");
  gesture::testing::WriteBytes(dir + "/timing.json", SmallRender().timing.dump());
  try {
    LoadRenderFolder(dir);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "report.input");
    EXPECT_EQ(e.where().line, 3) << e.what();
  }
}

}  // namespace
}  // namespace gesture::review
