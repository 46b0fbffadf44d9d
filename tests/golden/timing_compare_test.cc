// A timing report against its golden: moved strokes, appeared/vanished gestures, changed clips, tolerance.
#include "golden/timing_compare.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "report/test_timing.h"

namespace gesture::golden {
namespace {

using report::fixture::Gesture;
using report::fixture::ThreeGestures;

report::TimingReport Parse(const nlohmann::json& doc) { return report::ParseTimingReport(doc.dump(), "t.json"); }

TEST(TimingCompareTest, IdenticalReportsMatch) {
  const TimingComparison cmp = CompareTimings(Parse(ThreeGestures()), Parse(ThreeGestures()));
  EXPECT_TRUE(cmp.ok());
  EXPECT_EQ(cmp.matched, 3);
  EXPECT_DOUBLE_EQ(cmp.tolerance_ms, 33.3);  // one frame period of the golden
}

TEST(TimingCompareTest, AStrokeThatMovedMoreThanOneFrameIsNamed) {
  auto actual = ThreeGestures();
  actual["gestures"][1]["sim_stroke_ms"] = 740.0;  // +40 ms
  actual["gestures"][1]["delta_ms"] = -260.0;
  actual["gestures"][2]["sim_stroke_ms"] = 1950.0;  // +30 ms: within one frame
  actual["gestures"][2]["delta_ms"] = -50.0;
  const TimingComparison cmp = CompareTimings(Parse(actual), Parse(ThreeGestures()));
  ASSERT_EQ(cmp.findings.size(), 1u);
  const TimingFinding& f = cmp.findings[0];
  EXPECT_EQ(f.kind, TimingFinding::Kind::kMoved);
  EXPECT_EQ(f.word, "wave");
  EXPECT_EQ(f.clip, "joy_mid");
  EXPECT_EQ(f.field, "sim_stroke_ms");
  EXPECT_DOUBLE_EQ(f.moved_ms, 40.0);
  EXPECT_EQ(f.Describe(),
            "'wave' (word 2, clip joy_mid): sim_stroke_ms moved +40.0 ms (700.0 -> 740.0; tolerance 33.3 ms)");
}

TEST(TimingCompareTest, ToleranceCanBeSet) {
  auto actual = ThreeGestures();
  actual["gestures"][2]["sim_stroke_ms"] = 1930.0;  // +10 ms
  actual["gestures"][2]["delta_ms"] = -70.0;
  EXPECT_TRUE(CompareTimings(Parse(actual), Parse(ThreeGestures())).ok());
  EXPECT_TRUE(CompareTimings(Parse(actual), Parse(ThreeGestures()), {.tolerance_ms = 10.0}).ok());  // inclusive
  const auto cmp = CompareTimings(Parse(actual), Parse(ThreeGestures()), {.tolerance_ms = 9.9});
  ASSERT_EQ(cmp.findings.size(), 1u);
  EXPECT_EQ(cmp.findings[0].word, "boat");
  EXPECT_THROW(CompareTimings(Parse(actual), Parse(ThreeGestures()), {.tolerance_ms = -1.0}), Error);
}

TEST(TimingCompareTest, StartsFramesAndOnsetsAreComparedToo) {
  auto actual = ThreeGestures();
  actual["gestures"][0]["start_ms"] = -250.0;        // was -50: the clip now starts 200 ms earlier
  actual["gestures"][0]["frame_stroke_ms"] = 500.0;  // was 425
  actual["gestures"][0]["frame_delta_ms"] = 0.0;
  const auto cmp = CompareTimings(Parse(actual), Parse(ThreeGestures()));
  ASSERT_EQ(cmp.findings.size(), 2u);
  EXPECT_EQ(cmp.findings[0].field, "start_ms");
  EXPECT_DOUBLE_EQ(cmp.findings[0].moved_ms, -200.0);
  EXPECT_EQ(cmp.findings[0].clip, "joy_high");
  EXPECT_EQ(cmp.findings[1].field, "frame_stroke_ms");
  // A --no-video report has no frame strokes: nothing to compare there, no finding.
  actual = ThreeGestures();
  for (auto& g : actual["gestures"]) g["frame_stroke_ms"] = nullptr, g["frame_delta_ms"] = nullptr;
  EXPECT_TRUE(CompareTimings(Parse(actual), Parse(ThreeGestures())).ok());
}

TEST(TimingCompareTest, AppearedVanishedAndChangedClip) {
  auto actual = ThreeGestures();
  actual["gestures"][1]["clip"] = "joy_high";
  actual["gestures"].erase(2);  // boat vanished
  actual["gestures"].push_back(Gesture("rocks", 9, "joy_low", 3000.0, 2950.0));
  actual["summary"]["gestures"] = 3;
  const auto cmp = CompareTimings(Parse(actual), Parse(ThreeGestures()));
  ASSERT_EQ(cmp.findings.size(), 3u);
  EXPECT_EQ(cmp.matched, 2);
  EXPECT_EQ(cmp.findings[0].Describe(), "'wave' (word 2): clip changed joy_mid -> joy_high");
  EXPECT_EQ(cmp.findings[1].Describe(),
            "'boat' (word 6, clip joy_low): gesture vanished (the golden's stroke was at 1920.0 ms)");
  EXPECT_EQ(cmp.findings[2].Describe(),
            "'rocks' (word 9, clip joy_low): gesture appeared (stroke at 2950.0 ms; the golden has no gesture here)");
}

// A video that stopped passing its check is a finding; its measured figures moving is not, nor a video that
// failed in the golden too, nor a golden without a video section.
TEST(TimingCompareTest, AVideoThatStoppedPassingIsAFinding) {
  auto passed = ThreeGestures(), failed = ThreeGestures(), noisy = ThreeGestures();
  passed["video"] = report::fixture::VideoSection();
  failed["video"] = report::fixture::VideoSection(/*pass=*/false);
  noisy["video"] = report::fixture::VideoSection();
  noisy["video"]["audio_lag_ms"] = -0.4;
  noisy["video"]["av_offset_ms"] = 0.3;
  noisy["video"]["max_stroke_frame_diff"] = 1.7;
  noisy["video"]["matched_onsets"] = 30;

  const TimingComparison cmp = CompareTimings(Parse(failed), Parse(passed));
  ASSERT_EQ(cmp.findings.size(), 1u);
  EXPECT_EQ(cmp.findings[0].kind, TimingFinding::Kind::kVideoFailed);
  EXPECT_EQ(cmp.findings[0].Describe(),
            "video: the delivered video failed its check: audio lag +40.0 ms against speech.wav (cross-correlation, "
            "relative to the first frame; limit 1.0 ms); only 6 of 35 speech.wav onsets have an onset in the video's "
            "audio within 23.2 ms (limit 80%)");
  EXPECT_EQ(CompareTimings(Parse(failed), Parse(ThreeGestures())).findings.size(), 1u);
  EXPECT_TRUE(CompareTimings(Parse(noisy), Parse(passed)).ok());
  EXPECT_TRUE(CompareTimings(Parse(failed), Parse(failed)).ok());
  EXPECT_TRUE(CompareTimings(Parse(passed), Parse(ThreeGestures())).ok());
  EXPECT_TRUE(CompareTimings(Parse(ThreeGestures()), Parse(failed)).ok()) << "a --no-video render";
}

TEST(TimingCompareTest, MatchesByWordIndexAndWord) {
  // Same word at another index is another gesture.
  auto actual = ThreeGestures();
  actual["gestures"][0]["word_index"] = 4;
  const auto cmp = CompareTimings(Parse(actual), Parse(ThreeGestures()));
  ASSERT_EQ(cmp.findings.size(), 2u);
  EXPECT_EQ(cmp.findings[0].kind, TimingFinding::Kind::kVanished);
  EXPECT_EQ(cmp.findings[0].word_index, 1);
  EXPECT_EQ(cmp.findings[1].kind, TimingFinding::Kind::kAppeared);
  EXPECT_EQ(cmp.findings[1].word_index, 4);
}

// Beats: {time_ms, amplitude} on neck_pitch, as timing.json lists them.
nlohmann::json WithBeats(const std::vector<std::pair<double, double>>& beats) {
  auto doc = ThreeGestures();
  doc["beats"] = nlohmann::json::array();
  for (const auto& [t, a] : beats)
    doc["beats"].push_back(
        {{"time_ms", t}, {"amplitude", a}, {"joint", "neck_pitch"}, {"source", "onset"}, {"word_index", 2}});
  return doc;
}

std::vector<std::string> Described(const TimingComparison& cmp) {
  std::vector<std::string> out;
  for (const TimingFinding& f : cmp.findings) out.push_back(f.Describe());
  return out;
}

TEST(TimingCompareTest, BeatsWithinTheToleranceMatch) {
  const auto golden = WithBeats({{400, 0.09}, {700, -0.05}, {1000, 0.08}});
  const auto actual = WithBeats({{420, 0.095}, {690, -0.052}, {1030, 0.08}});  // moved < 33.3 ms, amplitudes < 10%
  EXPECT_TRUE(CompareTimings(Parse(actual), Parse(golden)).ok());
}

TEST(TimingCompareTest, BeatsThatMovedAppearedVanishedOrChangedAmplitudeAreNamed) {
  const auto golden = WithBeats({{400, 0.09}, {700, -0.05}, {1000, 0.08}});
  const auto actual = WithBeats({{400, 0.09}, {760, -0.05}, {1000, 0.06}, {1500, 0.07}});
  const TimingComparison cmp = CompareTimings(Parse(actual), Parse(golden));
  EXPECT_EQ(Described(cmp), (std::vector<std::string>{
                                "beat at 700.0 ms (neck_pitch): vanished",
                                "beat at 760.0 ms (neck_pitch): appeared",
                                "beat at 1000.0 ms (neck_pitch): amplitude neck_pitch 0.08 -> neck_pitch 0.06 "
                                "(tolerance 0.0081)",
                                "beat at 1500.0 ms (neck_pitch): appeared",
                            }));
  EXPECT_EQ(cmp.findings[2].kind, TimingFinding::Kind::kBeatAmplitude);
}

TEST(TimingCompareTest, ABeatLayerAgainstAGoldenWithoutOneIsAFinding) {
  const TimingComparison cmp = CompareTimings(Parse(WithBeats({{400, 0.09}})), Parse(ThreeGestures()));
  ASSERT_EQ(cmp.findings.size(), 1u);
  EXPECT_EQ(cmp.findings[0].kind, TimingFinding::Kind::kBeatAppeared);
  // and the other way round: the golden's beats are gone
  const TimingComparison gone = CompareTimings(Parse(ThreeGestures()), Parse(WithBeats({{400, 0.09}})));
  ASSERT_EQ(gone.findings.size(), 1u);
  EXPECT_EQ(gone.findings[0].kind, TimingFinding::Kind::kBeatVanished);
}

}  // namespace
}  // namespace gesture::golden
