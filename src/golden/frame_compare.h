// Frame goldens: a low-resolution frame compared with a golden PNG, pixel by pixel with a tolerance, and a diff
// picture for a reviewer when they differ.
//
//   gesture::golden::FrameComparison cmp =
//       gesture::golden::CompareFrameWithGolden(frame, "renders/regression/wave/frames/w03_wave.png",
//                                               "out/wave/diff/w03_wave.png");
//   if (!cmp.pass) std::puts(cmp.Describe().c_str());   // the diff PNG has been written
#pragma once

#include <string>

#include "image/image.h"

namespace gesture::golden {

struct FrameTolerance {
  int pixel_threshold = 24;         // a pixel differs when any channel differs by more than this (0..255)
  double max_fraction_over = 0.01;  // the frame fails when more than this fraction of its pixels differ
};

struct FrameComparison {
  bool pass = false;
  bool size_mismatch = false;               // the sizes differ (then `diff` is empty)
  int width = 0, height = 0;                // the frame
  int golden_width = 0, golden_height = 0;  // the golden
  image::ImageDiff diff;
  FrameTolerance tolerance;
  std::string Describe() const;  // "1.3% of pixels differ by more than 24 (max 180, mean 2.1; allowed 1.0%)"
};

FrameComparison CompareFrames(const image::Image& actual, const image::Image& golden,
                              const FrameTolerance& tolerance = {});

// Golden | actual | difference, side by side with labels; in the difference, pixels over the threshold are red,
// the others a dimmed grey copy of the golden. Frames of different sizes are shown side by side without a
// difference panel.
image::Image MakeDiffImage(const image::Image& actual, const image::Image& golden, int pixel_threshold);

// Reads the golden PNG (Error "image.read" when it cannot), compares, and on failure writes MakeDiffImage to
// diff_path (when not empty; its folder must exist).
FrameComparison CompareFrameWithGolden(const image::Image& actual, const std::string& golden_path,
                                       const std::string& diff_path, const FrameTolerance& tolerance = {});

}  // namespace gesture::golden
