#include "image/image.h"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cstdlib>

#include "core/error.h"
#include "core/file_util.h"

namespace gesture::image {
namespace {

void AppendToString(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<size_t>(size));
}

}  // namespace

void WritePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0) throw Error("image.write", "empty image", {.file = path});
  std::string encoded;
  if (stbi_write_png_to_func(&AppendToString, &encoded, image.width, image.height, 3, image.rgb.data(),
                             image.width * 3) == 0) {
    throw Error("image.write", "PNG encoding failed", {.file = path});
  }
  WriteFileAtomic(path, encoded);
}

Image ReadPng(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  unsigned char* pixels = stbi_load(path.c_str(), &w, &h, &channels, 3);
  if (pixels == nullptr) {
    throw Error("image.read", std::string("cannot read image: ") + stbi_failure_reason(), {.file = path});
  }
  Image image(w, h);
  std::copy(pixels, pixels + image.rgb.size(), image.rgb.begin());
  stbi_image_free(pixels);
  return image;
}

Image Downscale(const Image& image, int factor) {
  if (factor <= 1) return image;
  Image out(image.width / factor, image.height / factor);
  const int area = factor * factor;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < factor; ++dy) {
          const uint8_t* src = image.row(y * factor + dy) + static_cast<size_t>(x * factor) * 3 + c;
          for (int dx = 0; dx < factor; ++dx) sum += src[dx * 3];
        }
        out.row(y)[x * 3 + c] = static_cast<uint8_t>((sum + area / 2) / area);
      }
    }
  }
  return out;
}

ImageDiff CompareImages(const Image& a, const Image& b, int pixel_threshold) {
  if (a.width != b.width || a.height != b.height) {
    throw Error("image.size_mismatch", "cannot compare " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                                           " with " + std::to_string(b.width) + "x" + std::to_string(b.height));
  }
  ImageDiff diff;
  long long total = 0;
  long long over = 0;
  const size_t pixels = static_cast<size_t>(a.width) * static_cast<size_t>(a.height);
  for (size_t p = 0; p < pixels; ++p) {
    int pixel_max = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(static_cast<int>(a.rgb[p * 3 + c]) - static_cast<int>(b.rgb[p * 3 + c]));
      total += d;
      pixel_max = std::max(pixel_max, d);
    }
    diff.max_abs = std::max(diff.max_abs, pixel_max);
    if (pixel_max > pixel_threshold) ++over;
  }
  diff.mean_abs = pixels > 0 ? static_cast<double>(total) / static_cast<double>(pixels * 3) : 0.0;
  diff.fraction_over = pixels > 0 ? static_cast<double>(over) / static_cast<double>(pixels) : 0.0;
  return diff;
}

Image ContactSheet(const std::vector<Image>& frames, const ContactSheetParams& params) {
  if (frames.empty()) throw Error("image.contact_sheet", "no frames");
  const int factor = std::max(1, (frames[0].width + params.thumb_width / 2) / std::max(1, params.thumb_width));
  const int tw = frames[0].width / factor;
  const int th = frames[0].height / factor;
  const int columns = std::max(1, std::min(params.columns, static_cast<int>(frames.size())));
  const int rows = (static_cast<int>(frames.size()) + columns - 1) / columns;
  Image sheet(columns * tw + (columns + 1) * params.gap, rows * th + (rows + 1) * params.gap);
  std::fill(sheet.rgb.begin(), sheet.rgb.end(), params.background);
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].width != frames[0].width || frames[i].height != frames[0].height) {
      throw Error("image.size_mismatch", "contact sheet frames must share one size");
    }
    const Image thumb = Downscale(frames[i], factor);
    const int col = static_cast<int>(i) % columns;
    const int row = static_cast<int>(i) / columns;
    const int x0 = params.gap + col * (tw + params.gap);
    const int y0 = params.gap + row * (th + params.gap);
    for (int y = 0; y < th; ++y) {
      std::copy(thumb.row(y), thumb.row(y) + static_cast<size_t>(tw) * 3,
                sheet.row(y0 + y) + static_cast<size_t>(x0) * 3);
    }
  }
  return sheet;
}

}  // namespace gesture::image
