// One label per pixel (rows top-down): which part of the scene a segmentation render saw there (for
// render::Renderer::RenderLabels, the geom id + 1).
#pragma once

#include <cstdint>
#include <vector>

namespace gesture::image {

struct LabelImage {
  int width = 0;
  int height = 0;
  std::vector<uint16_t> labels;  // width * height, row-major, top row first; 0: background

  LabelImage() = default;
  LabelImage(int w, int h) : width(w), height(h), labels(static_cast<size_t>(w) * static_cast<size_t>(h), 0) {}
  uint16_t at(int x, int y) const { return labels[static_cast<size_t>(y) * static_cast<size_t>(width) + x]; }
};

}  // namespace gesture::image
