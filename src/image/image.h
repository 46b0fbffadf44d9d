// Module image: 8-bit RGB images, PNG read/write, downscale, comparison, drawing and contact sheets.
// 8-bit RGB images (rows top-down) and the PNG/contact-sheet writers used for snapshots and goldens.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gesture::image {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3, row-major, top row first

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<size_t>(w) * static_cast<size_t>(h) * 3, 0) {}
  uint8_t* row(int y) { return rgb.data() + static_cast<size_t>(y) * static_cast<size_t>(width) * 3; }
  const uint8_t* row(int y) const { return rgb.data() + static_cast<size_t>(y) * static_cast<size_t>(width) * 3; }
};

// Writes a PNG atomically. Throws Error "image.write".
void WritePng(const std::string& path, const Image& image);
// Reads an 8-bit PNG (converted to RGB). Throws Error "image.read".
Image ReadPng(const std::string& path);

// Box-filter downscale by an integer factor (1 returns a copy).
Image Downscale(const Image& image, int factor);

// Per-channel absolute differences between two images of the same size. Throws "image.size_mismatch".
struct ImageDiff {
  double mean_abs = 0.0;       // mean over all channels, 0..255
  int max_abs = 0;             // largest channel difference
  double fraction_over = 0.0;  // fraction of pixels with any channel differing by more than the threshold
};
ImageDiff CompareImages(const Image& a, const Image& b, int pixel_threshold = 16);

struct ContactSheetParams {
  int columns = 4;
  int thumb_width = 320;  // each frame is scaled (box filter, nearest integer factor) to about this width
  int gap = 4;            // pixels between thumbnails
  uint8_t background = 32;
};
// Lays frames out in a grid, left to right, top to bottom.
Image ContactSheet(const std::vector<Image>& frames, const ContactSheetParams& params = {});

}  // namespace gesture::image
