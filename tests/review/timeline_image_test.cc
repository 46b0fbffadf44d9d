#include "review/timeline_image.h"

#include <gtest/gtest.h>

#include <cmath>

#include "review_fixture.h"
#include "support/temp_dir.h"

namespace gesture::review {
namespace {

using testing::SmallRender;
using testing::SmallRenderWithBeats;
using testing::SmallRenderWithoutGestures;

bool IsWhite(const image::Image& img, int x, int y) {
  const uint8_t* p = img.row(y) + x * 3;
  return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

Color At(const image::Image& img, int x, int y) {
  const uint8_t* p = img.row(y) + x * 3;
  return {p[0], p[1], p[2]};
}

TEST(TimelineImageTest, SizeFollowsWidthAndLanes) {
  const ReviewData data = ReviewDataFromJson(SmallRender());
  const image::Image img = DrawTimeline(data, {.width = 1000});
  const TimelineLayout l = LayoutTimeline(data, {.width = 1000});
  EXPECT_EQ(img.width, 1000);
  EXPECT_EQ(img.height, l.height);
  ASSERT_EQ(data.lanes, 2);
  // one more lane, one lane height taller
  RenderJson in = SmallRender();
  in.timeline["gestures"][2]["start_ms"] = 600.0;
  in.timeline["gestures"][2]["end_ms"] = 2900.0;
  const ReviewData three = ReviewDataFromJson(in);
  ASSERT_EQ(three.lanes, 3);
  EXPECT_EQ(DrawTimeline(three, {.width = 1000}).height, img.height + l.lane_height);
}

TEST(TimelineImageTest, GestureBarsAreDrawnInTheirBandColours) {
  const ReviewData data = ReviewDataFromJson(SmallRender());
  const image::Image img = DrawTimeline(data);
  const TimelineLayout l = LayoutTimeline(data);
  for (const ReviewGesture& g : data.gestures) {
    const int y = l.LaneTop(g.lane) + l.bar_inset + 2;
    const int x0 = static_cast<int>(std::lround(l.XOf(g.start_ms))) + 2;
    const int x1 = static_cast<int>(std::lround(l.XOf(g.end_ms))) - 2;
    int filled = 0, coloured = 0;
    for (int x = x0; x < x1; ++x) {
      filled += IsWhite(img, x, y) ? 0 : 1;
      coloured += At(img, x, y) == Lighten(BandColor(g.band), 0.6) ? 1 : 0;
    }
    EXPECT_EQ(filled, x1 - x0) << g.clip;          // the whole bar is drawn
    EXPECT_GT(coloured, (x1 - x0) / 2) << g.clip;  // mostly in its band's colour (markers and label on top)
  }
  // a tight, a lenient and a miss bar: three different colours
  EXPECT_NE(BandColor("tight"), BandColor("lenient"));
  EXPECT_NE(BandColor("lenient"), BandColor("miss"));
}

TEST(TimelineImageTest, MarksPlannedAndMeasuredStrokes) {
  const ReviewData data = ReviewDataFromJson(SmallRender());
  const image::Image img = DrawTimeline(data);
  const TimelineLayout l = LayoutTimeline(data);
  const ReviewGesture& g = data.gestures[1];  // planned 720, sim 950, frame 960 ms
  const int mid = l.LaneTop(g.lane) + l.bar_inset + l.bar_height / 2;
  EXPECT_EQ(At(img, static_cast<int>(std::lround(l.XOf(g.planned_stroke_ms))), mid), kPlannedColor);
  EXPECT_EQ(At(img, static_cast<int>(std::lround(l.XOf(*g.sim_stroke_ms))), mid), kSimColor);
  EXPECT_EQ(At(img, static_cast<int>(std::lround(l.XOf(*g.frame_stroke_ms))), mid), kFrameColor);
  // the word track has its boxes, the axis its line
  const int word_y = l.words_top + l.words_height / 2;
  EXPECT_FALSE(IsWhite(img, static_cast<int>(std::lround(l.XOf(2300.0))), word_y));  // "mountain"
  EXPECT_TRUE(IsWhite(img, static_cast<int>(std::lround(l.XOf(2850.0))), word_y));   // after the last word
  EXPECT_FALSE(IsWhite(img, (l.plot_left + l.plot_right) / 2, l.axis_top));
}

TEST(TimelineImageTest, SameInputsSamePixelsAndPng) {
  const ReviewData data = ReviewDataFromJson(SmallRender());
  const image::Image a = DrawTimeline(data);
  const image::Image b = DrawTimeline(ReviewDataFromJson(SmallRender()));
  EXPECT_EQ(a.rgb, b.rgb);
  const std::string dir = gesture::testing::TempDir("review");
  image::WritePng(dir + "/timeline.png", a);
  const image::Image back = image::ReadPng(dir + "/timeline.png");
  EXPECT_EQ(back.width, a.width);
  EXPECT_EQ(back.rgb, a.rgb);
}

int CountColor(const image::Image& img, const Color& color) {
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) n += At(img, x, y) == color ? 1 : 0;
  }
  return n;
}

// A stem per beat from the lane's zero line: up for a positive amplitude, down for a negative one, the largest
// amplitude reaching 13 px.
TEST(TimelineImageTest, DrawsTheBeatLaneUnderTheGestures) {
  const ReviewData data = ReviewDataFromJson(SmallRenderWithBeats());
  const image::Image img = DrawTimeline(data);
  const TimelineLayout l = LayoutTimeline(data);
  EXPECT_EQ(img.height, DrawTimeline(ReviewDataFromJson(SmallRender())).height + l.lane_height);
  const int mid = l.beats_mid();
  const int up = static_cast<int>(std::lround(l.XOf(750.0)));     // +0.06, the largest
  const int down = static_cast<int>(std::lround(l.XOf(1350.0)));  // -0.03: half as long, downwards
  EXPECT_EQ(At(img, up, mid - 1), kBeatColor);
  EXPECT_EQ(At(img, up, mid - 10), kBeatColor);
  EXPECT_EQ(At(img, up, mid - 13), kBeatColor);  // its tip
  EXPECT_TRUE(IsWhite(img, up, mid - 16));
  EXPECT_TRUE(IsWhite(img, up, mid + 4));
  EXPECT_EQ(At(img, down, mid + 5), kBeatColor);
  EXPECT_TRUE(IsWhite(img, down, mid + 10));
  EXPECT_TRUE(IsWhite(img, down, mid - 4));
  // the zero line between beats, and nothing of the lane above it
  EXPECT_EQ(At(img, static_cast<int>(std::lround(l.XOf(1800.0))), mid), kBeatBaseColor);
  EXPECT_TRUE(IsWhite(img, static_cast<int>(std::lround(l.XOf(1800.0))), mid - 5));
}

// A render without a beat layer (made before it, --no-beats, no beat style) gets the still it had before.
TEST(TimelineImageTest, WithoutABeatLayerThereIsNoBeatLane) {
  const image::Image before = DrawTimeline(ReviewDataFromJson(SmallRender()));
  EXPECT_EQ(CountColor(before, kBeatColor), 0);
  EXPECT_EQ(CountColor(before, kBeatBaseColor), 0);
  RenderJson off = SmallRender();
  off.timeline["beat_layer"] = nullptr;
  off.timeline["beats"] = nlohmann::json::array();
  const image::Image img = DrawTimeline(ReviewDataFromJson(off));
  EXPECT_EQ(img.height, before.height);
  EXPECT_EQ(img.rgb, before.rgb);
  EXPECT_GT(CountColor(DrawTimeline(ReviewDataFromJson(SmallRenderWithBeats())), kBeatColor), 0);
}

TEST(TimelineImageTest, DrawsWithoutGestures) {
  const RenderJson in = SmallRenderWithoutGestures();
  const ReviewData data = ReviewDataFromJson(in);
  const image::Image img = DrawTimeline(data, {.width = 640});
  EXPECT_EQ(img.width, 640);
  EXPECT_GT(img.height, 0);
}

}  // namespace
}  // namespace gesture::review
