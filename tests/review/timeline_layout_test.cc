// The timeline geometry and labels the page and the PNG share: lanes stack, x maps time linearly, tick steps
// keep labels apart, and numbers print as the page shows them.
#include "review/timeline_layout.h"

#include <gtest/gtest.h>

#include "review/review_fixture.h"

namespace gesture::review {
namespace {

TEST(TimelineLayoutTest, TimeMapsLinearlyOntoThePlot) {
  ReviewData data = ReviewDataFromJson(testing::SmallRender());
  const TimelineLayout l = LayoutTimeline(data, {.width = 1000});
  EXPECT_EQ(l.width, 1000);
  EXPECT_DOUBLE_EQ(l.duration_ms, 3000.0);
  EXPECT_DOUBLE_EQ(l.XOf(0.0), l.plot_left);
  EXPECT_DOUBLE_EQ(l.XOf(3000.0), l.plot_right);
  EXPECT_DOUBLE_EQ(l.XOf(1500.0), (l.plot_left + l.plot_right) / 2.0);
  EXPECT_EQ(l.lanes, data.lanes);
  EXPECT_EQ(l.LaneTop(1) - l.LaneTop(0), l.lane_height);
  EXPECT_EQ(l.tracks_bottom(), l.gestures_top + l.lanes * l.lane_height);
  EXPECT_GT(l.axis_top, l.tracks_bottom());
  EXPECT_GT(l.height, l.legend_top);
}

TEST(TimelineLayoutTest, MoreLanesMakeATallerTimelineAndTheWidthHasAFloor) {
  ReviewData data = ReviewDataFromJson(testing::SmallRender());
  data.lanes = 1;
  const int one = LayoutTimeline(data).height;
  data.lanes = 3;
  const TimelineLayout three = LayoutTimeline(data);
  EXPECT_EQ(three.height - one, 2 * three.lane_height);
  EXPECT_EQ(LayoutTimeline(data, {.width = 10}).width, 320);
  EXPECT_EQ(LayoutTimeline(data, {.text_scale = 2}).lane_height, 2 * three.lane_height);
}

TEST(TimelineLayoutTest, TheBeatLaneSitsUnderTheGestureLanes) {
  const ReviewData without = ReviewDataFromJson(testing::SmallRender());
  const ReviewData with = ReviewDataFromJson(testing::SmallRenderWithBeats());
  const TimelineLayout a = LayoutTimeline(without);
  const TimelineLayout b = LayoutTimeline(with);
  EXPECT_EQ(a.beats_height, 0);  // no lane: the timeline of a render without a beat layer is as it was
  EXPECT_EQ(a.tracks_bottom(), a.gestures_top + a.lanes * a.lane_height);
  EXPECT_EQ(b.beats_top, b.gestures_top + b.lanes * b.lane_height);
  EXPECT_EQ(b.beats_height, b.lane_height);
  EXPECT_EQ(b.tracks_bottom(), b.beats_top + b.beats_height);
  EXPECT_EQ(b.beats_mid(), b.beats_top + b.lane_height / 2);
  EXPECT_EQ(b.axis_top - a.axis_top, b.lane_height);
  EXPECT_EQ(b.height - a.height, b.lane_height);
}

TEST(TimelineLayoutTest, BeatTicksScaleWithTheLargestAmplitudeAndKeepTheSign) {
  const TimelineLayout l = LayoutTimeline(ReviewDataFromJson(testing::SmallRenderWithBeats()));
  const double reach = l.beats_height / 2.0 - 2.0;  // 13 px
  EXPECT_DOUBLE_EQ(reach, 13.0);
  EXPECT_DOUBLE_EQ(l.BeatTick(0.06, 0.06), reach);
  EXPECT_DOUBLE_EQ(l.BeatTick(-0.03, 0.06), -reach / 2);
  EXPECT_DOUBLE_EQ(l.BeatTick(0.001, 0.06), 2.0);  // never shorter than 2 px
  EXPECT_DOUBLE_EQ(l.BeatTick(-0.001, 0.06), -2.0);
  EXPECT_DOUBLE_EQ(l.BeatTick(0.0, 0.0), reach);  // all zero: full length, up
  const ReviewData data = ReviewDataFromJson(testing::SmallRenderWithBeats());
  EXPECT_DOUBLE_EQ(MaxAbsBeatAmplitude(data.beats), 0.06);
  EXPECT_DOUBLE_EQ(MaxAbsBeatAmplitude({}), 0.0);
}

TEST(TimelineLayoutTest, ScoresPrintWithTheirChanceAndLift) {
  EXPECT_EQ(ScoreWithChance(0.652, 0.543), "0.652 (chance 0.543, lift +0.109)");
  EXPECT_EQ(ScoreWithChance(0.5, 0.548), "0.500 (chance 0.548, lift -0.048)");
  EXPECT_EQ(ScoreWithChance(0.6524, 0.5426), "0.652 (chance 0.543, lift +0.109)");  // the lift of the printed figures
  EXPECT_EQ(ScoreWithChance(0.61, 0.61), "0.610 (chance 0.610, lift +0.000)");
}

TEST(TimelineLayoutTest, TickStepsKeepLabelsSeventyPixelsApart) {
  EXPECT_DOUBLE_EQ(TickStepMs(3000.0, 2100), 100.0);  // 100 ms = 70 px
  EXPECT_DOUBLE_EQ(TickStepMs(3000.0, 2000), 250.0);  // 100 ms would be 66.7 px
  EXPECT_DOUBLE_EQ(TickStepMs(6000.0, 1000), 500.0);
  EXPECT_DOUBLE_EQ(TickStepMs(60000.0, 1000), 5000.0);
  EXPECT_DOUBLE_EQ(TickStepMs(3.6e6, 1000), 120000.0);  // an hour: the largest step
  EXPECT_DOUBLE_EQ(TickStepMs(1000.0, 0), 120000.0);    // a zero-width plot counts as 1 px: no division by zero
}

TEST(TimelineLayoutTest, LabelsAndColours) {
  EXPECT_EQ(FormatMs(std::nullopt), "-");
  EXPECT_EQ(FormatMs(-80.74), "-80.7");
  EXPECT_EQ(FormatMs(-0.04), "0.0");
  EXPECT_EQ(FormatAxisSeconds(1500.0, 500.0), "1.5 s");
  EXPECT_EQ(FormatAxisSeconds(1250.0, 250.0), "1.25 s");
  EXPECT_EQ(FormatAxisSeconds(2000.0, 1000.0), "2 s");
  EXPECT_EQ(CssColor(BandColor("tight")), "#2e9d4a");
  EXPECT_EQ(BandColor(""), BandColor("unknown"));
  EXPECT_EQ(Lighten({0, 100, 255}, 0.5), (Color{128, 178, 255}));
  EXPECT_EQ(Lighten({10, 10, 10}, 2.0), (Color{255, 255, 255}));  // clamped
  report::TimingSummary s;
  s.gestures = 1;
  s.tight = 1;
  s.pass = true;
  EXPECT_EQ(SummaryText(s), "1 gesture: 1 tight, 0 lenient, 0 miss, PASS");
  s.gestures = 3;
  s.miss = 2;
  s.pass = false;
  EXPECT_EQ(SummaryText(s), "3 gestures: 1 tight, 0 lenient, 2 miss, FAIL");
}

}  // namespace
}  // namespace gesture::review
