#include "golden/frame_compare.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "image/draw.h"

namespace gesture::golden {
namespace {

void Blit(image::Image& dst, const image::Image& src, int x0, int y0) {
  for (int y = 0; y < src.height && y0 + y < dst.height; ++y) {
    for (int x = 0; x < src.width && x0 + x < dst.width; ++x) {
      const uint8_t* s = src.row(y) + x * 3;
      uint8_t* d = dst.row(y0 + y) + (x0 + x) * 3;
      d[0] = s[0], d[1] = s[1], d[2] = s[2];
    }
  }
}

}  // namespace

std::string FrameComparison::Describe() const {
  char buf[200];
  if (size_mismatch) {
    std::snprintf(buf, sizeof buf, "frame is %dx%d but the golden is %dx%d", width, height, golden_width,
                  golden_height);
  } else {
    std::snprintf(buf, sizeof buf, "%.2f%% of pixels differ by more than %d (max %d, mean %.2f; allowed %.2f%%)",
                  100.0 * diff.fraction_over, tolerance.pixel_threshold, diff.max_abs, diff.mean_abs,
                  100.0 * tolerance.max_fraction_over);
  }
  return buf;
}

FrameComparison CompareFrames(const image::Image& actual, const image::Image& golden, const FrameTolerance& tolerance) {
  FrameComparison out;
  out.tolerance = tolerance;
  out.width = actual.width, out.height = actual.height;
  out.golden_width = golden.width, out.golden_height = golden.height;
  if (actual.width != golden.width || actual.height != golden.height) {
    out.size_mismatch = true;
    return out;
  }
  out.diff = image::CompareImages(actual, golden, tolerance.pixel_threshold);
  out.pass = out.diff.fraction_over <= tolerance.max_fraction_over;
  return out;
}

image::Image MakeDiffImage(const image::Image& actual, const image::Image& golden, int pixel_threshold) {
  const bool same_size = actual.width == golden.width && actual.height == golden.height;
  const int gap = 4, label_h = 12;
  const int panels = same_size ? 3 : 2;
  const int w = golden.width + actual.width + (same_size ? golden.width : 0) + gap * (panels + 1);
  const int h = std::max(golden.height, actual.height) + label_h + gap * 2;
  image::Image out(w, h);
  std::fill(out.rgb.begin(), out.rgb.end(), uint8_t{32});
  const image::Rgb white{230, 230, 230};
  int x = gap;
  image::DrawText(out, x, 2, "golden", white);
  Blit(out, golden, x, label_h + gap);
  x += golden.width + gap;
  image::DrawText(out, x, 2, "actual", white);
  Blit(out, actual, x, label_h + gap);
  x += actual.width + gap;
  if (same_size) {
    image::Image diff(golden.width, golden.height);
    for (int y = 0; y < golden.height; ++y) {
      const uint8_t* a = actual.row(y);
      const uint8_t* g = golden.row(y);
      uint8_t* d = diff.row(y);
      for (int i = 0; i < golden.width; ++i) {
        int m = 0;
        for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int(a[i * 3 + c]) - int(g[i * 3 + c])));
        if (m > pixel_threshold) {
          d[i * 3] = 255, d[i * 3 + 1] = 0, d[i * 3 + 2] = 0;
        } else {
          const uint8_t grey = static_cast<uint8_t>((int(g[i * 3]) + g[i * 3 + 1] + g[i * 3 + 2]) / 9);
          d[i * 3] = d[i * 3 + 1] = d[i * 3 + 2] = grey;
        }
      }
    }
    image::DrawText(out, x, 2, "diff > " + std::to_string(pixel_threshold), white);
    Blit(out, diff, x, label_h + gap);
  }
  return out;
}

FrameComparison CompareFrameWithGolden(const image::Image& actual, const std::string& golden_path,
                                       const std::string& diff_path, const FrameTolerance& tolerance) {
  const image::Image golden = image::ReadPng(golden_path);
  FrameComparison cmp = CompareFrames(actual, golden, tolerance);
  if (!cmp.pass && !diff_path.empty())
    image::WritePng(diff_path, MakeDiffImage(actual, golden, tolerance.pixel_threshold));
  return cmp;
}

}  // namespace gesture::golden
