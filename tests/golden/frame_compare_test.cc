// Frame goldens: per-pixel tolerance, the fraction of differing pixels, and the diff PNG on failure.
#include "golden/frame_compare.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "image/image.h"
#include "support/temp_dir.h"

namespace gesture::golden {
namespace {

image::Image Gradient(int w, int h) {
  image::Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = img.row(y) + x * 3;
      p[0] = static_cast<uint8_t>(x * 255 / w), p[1] = static_cast<uint8_t>(y * 255 / h), p[2] = 128;
    }
  return img;
}

TEST(FrameCompareTest, SmallDifferencesPass) {
  const image::Image golden = Gradient(40, 30);
  image::Image actual = golden;
  for (auto& v : actual.rgb) v = static_cast<uint8_t>(std::min(255, v + 10));  // below the 24 threshold
  const FrameComparison cmp = CompareFrames(actual, golden);
  EXPECT_TRUE(cmp.pass);
  EXPECT_EQ(cmp.diff.fraction_over, 0.0);
}

TEST(FrameCompareTest, ABlockThatMovedFails) {
  const image::Image golden = Gradient(40, 30);
  image::Image actual = golden;
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x) actual.row(y)[x * 3 + 2] = 255;  // 36 of 1200 pixels = 3%
  const FrameComparison cmp = CompareFrames(actual, golden);
  EXPECT_FALSE(cmp.pass);
  EXPECT_NEAR(cmp.diff.fraction_over, 0.03, 1e-9);
  EXPECT_EQ(cmp.Describe(), "3.00% of pixels differ by more than 24 (max 127, mean 1.27; allowed 1.00%)");
  EXPECT_TRUE(CompareFrames(actual, golden, {.pixel_threshold = 24, .max_fraction_over = 0.05}).pass);
  EXPECT_TRUE(CompareFrames(actual, golden, {.pixel_threshold = 127, .max_fraction_over = 0.01}).pass);
}

TEST(FrameCompareTest, SizeMismatchFails) {
  const FrameComparison cmp = CompareFrames(Gradient(40, 30), Gradient(80, 60));
  EXPECT_FALSE(cmp.pass);
  EXPECT_TRUE(cmp.size_mismatch);
  EXPECT_EQ(cmp.Describe(), "frame is 40x30 but the golden is 80x60");
}

TEST(FrameCompareTest, WritesADiffPngOnlyOnFailure) {
  const std::string dir = gesture::testing::TempDir("golden");
  const image::Image golden = Gradient(40, 30);
  image::WritePng(dir + "/golden.png", golden);
  EXPECT_TRUE(CompareFrameWithGolden(golden, dir + "/golden.png", dir + "/same_diff.png").pass);
  EXPECT_FALSE(std::filesystem::exists(dir + "/same_diff.png"));

  image::Image actual = golden;
  for (int y = 10; y < 20; ++y)
    for (int x = 10; x < 20; ++x) actual.row(y)[x * 3] = static_cast<uint8_t>(255 - actual.row(y)[x * 3]);
  const FrameComparison cmp = CompareFrameWithGolden(actual, dir + "/golden.png", dir + "/diff.png");
  EXPECT_FALSE(cmp.pass);
  const image::Image diff = image::ReadPng(dir + "/diff.png");
  EXPECT_GT(diff.width, 3 * golden.width);  // golden | actual | difference
  // The difference panel marks the changed block red.
  const int panel_x = 4 + 40 + 4 + 40 + 4, panel_y = 12 + 4;
  const uint8_t* p = diff.row(panel_y + 15) + (panel_x + 15) * 3;
  EXPECT_EQ(p[0], 255);
  EXPECT_EQ(p[1], 0);
  const uint8_t* q = diff.row(panel_y + 2) + (panel_x + 2) * 3;
  EXPECT_EQ(q[0], q[1]);  // unchanged: grey
}

}  // namespace
}  // namespace gesture::golden
