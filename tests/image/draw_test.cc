#include "image/draw.h"

#include <gtest/gtest.h>

namespace gesture::image {
namespace {

int CountColored(const Image& image, const Rgb& color) {
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = image.row(y) + x * 3;
      n += (p[0] == color[0] && p[1] == color[1] && p[2] == color[2]) ? 1 : 0;
    }
  }
  return n;
}

TEST(DrawTest, FillRectIsClippedToTheImage) {
  Image image(10, 8);
  FillRect(image, -5, 6, 20, 10, {255, 0, 0});
  EXPECT_EQ(CountColored(image, {255, 0, 0}), 10 * 2);
}

TEST(DrawTest, LineCoversItsEndpoints) {
  Image image(20, 20);
  DrawLine(image, 2, 3, 17, 3, {0, 255, 0});
  EXPECT_EQ(CountColored(image, {0, 255, 0}), 16);
  EXPECT_EQ(image.row(3)[2 * 3 + 1], 255);
  EXPECT_EQ(image.row(3)[17 * 3 + 1], 255);
}

TEST(DrawTest, TextDrawsInsideItsMeasuredBox) {
  Image image(200, 40);
  const std::string text = "joy / high";
  DrawText(image, 5, 5, text, {255, 255, 255}, 2);
  const int w = TextWidth(text, 2), h = TextHeight(text, 2);
  EXPECT_GT(w, 60);
  EXPECT_GT(h, 10);
  int inside = 0, outside = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.row(y)[x * 3] != 255) continue;
      (x >= 5 && x < 5 + w && y >= 5 && y < 5 + h + 2) ? ++inside : ++outside;
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_EQ(outside, 0);
}

TEST(DrawTest, DifferentTextsDrawDifferently) {
  Image a(100, 20), b(100, 20);
  DrawText(a, 0, 0, "low", {255, 255, 255});
  DrawText(b, 0, 0, "high", {255, 255, 255});
  EXPECT_NE(a.rgb, b.rgb);
}

}  // namespace
}  // namespace gesture::image
