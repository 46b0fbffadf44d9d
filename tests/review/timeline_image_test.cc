#include "review/timeline_image.h"

#include <gtest/gtest.h>

#include <cmath>

#include "review_fixture.h"
#include "support/temp_dir.h"

namespace gesture::review {
namespace {

using testing::SmallRender;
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

TEST(TimelineImageTest, DrawsWithoutGestures) {
  const RenderJson in = SmallRenderWithoutGestures();
  const ReviewData data = ReviewDataFromJson(in);
  const image::Image img = DrawTimeline(data, {.width = 640});
  EXPECT_EQ(img.width, 640);
  EXPECT_GT(img.height, 0);
}

}  // namespace
}  // namespace gesture::review
