#include "image/image.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"

namespace gesture::image {
namespace {

Image Gradient(int w, int h) {
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      image.row(y)[x * 3 + 0] = static_cast<uint8_t>(x * 255 / std::max(1, w - 1));
      image.row(y)[x * 3 + 1] = static_cast<uint8_t>(y * 255 / std::max(1, h - 1));
      image.row(y)[x * 3 + 2] = 7;
    }
  }
  return image;
}

TEST(ImageTest, PngRoundTripIsLossless) {
  const std::string path = (std::filesystem::temp_directory_path() / "gesture_image_test.png").string();
  const Image image = Gradient(33, 17);
  WritePng(path, image);
  const Image back = ReadPng(path);
  EXPECT_EQ(back.width, 33);
  EXPECT_EQ(back.height, 17);
  EXPECT_EQ(back.rgb, image.rgb);
  std::filesystem::remove(path);
}

TEST(ImageTest, ReadMissingPngFails) {
  try {
    ReadPng("/nonexistent.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "image.read");
  }
}

TEST(ImageTest, DownscaleAveragesBlocks) {
  Image image(4, 2);
  for (int x = 0; x < 4; ++x) image.row(0)[x * 3] = x < 2 ? 100 : 200;
  const Image small = Downscale(image, 2);
  ASSERT_EQ(small.width, 2);
  ASSERT_EQ(small.height, 1);
  EXPECT_EQ(small.row(0)[0], 50);   // (100 + 100 + 0 + 0) / 4
  EXPECT_EQ(small.row(0)[3], 100);  // (200 + 200 + 0 + 0) / 4
}

TEST(ImageTest, CompareImagesMeasuresDifferences) {
  Image a(2, 1), b(2, 1);
  b.row(0)[0] = 30;
  const ImageDiff diff = CompareImages(a, b, 16);
  EXPECT_EQ(diff.max_abs, 30);
  EXPECT_DOUBLE_EQ(diff.mean_abs, 5.0);
  EXPECT_DOUBLE_EQ(diff.fraction_over, 0.5);
  EXPECT_THROW(CompareImages(a, Image(3, 1)), Error);
}

TEST(ImageTest, ContactSheetLaysOutAGrid) {
  std::vector<Image> frames(5, Gradient(64, 48));
  const Image sheet = ContactSheet(frames, {.columns = 3, .thumb_width = 32, .gap = 2});
  EXPECT_EQ(sheet.width, 3 * 32 + 4 * 2);
  EXPECT_EQ(sheet.height, 2 * 24 + 3 * 2);
  EXPECT_EQ(sheet.row(0)[0], 32);  // background in the gap
}

}  // namespace
}  // namespace gesture::image
