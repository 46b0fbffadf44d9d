#include "image/draw.h"

#include <stb/stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace gesture::image {
namespace {

std::string Printable(const std::string& text) {
  std::string out = text;
  for (char& c : out) {
    const auto u = static_cast<unsigned char>(c);
    if (c != '\n' && (u < 32 || u > 126)) c = '?';
  }
  return out;
}

void PutPixel(Image& image, int x, int y, const Rgb& color) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
  uint8_t* p = image.row(y) + static_cast<size_t>(x) * 3;
  p[0] = color[0];
  p[1] = color[1];
  p[2] = color[2];
}

}  // namespace

void FillRect(Image& image, int x, int y, int width, int height, const Rgb& color) {
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(image.width, x + width), y1 = std::min(image.height, y + height);
  for (int yy = y0; yy < y1; ++yy) {
    for (int xx = x0; xx < x1; ++xx) PutPixel(image, xx, yy, color);
  }
}

void DrawLine(Image& image, int x0, int y0, int x1, int y1, const Rgb& color, int thickness) {
  const int steps = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
  const int half = std::max(1, thickness) / 2;
  for (int i = 0; i <= steps; ++i) {
    const double t = steps == 0 ? 0.0 : static_cast<double>(i) / steps;
    const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0)));
    const int y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
    FillRect(image, x - half, y - half, std::max(1, thickness), std::max(1, thickness), color);
  }
}

void DrawText(Image& image, int x, int y, const std::string& text, const Rgb& color, int scale) {
  std::string printable = Printable(text);
  if (printable.empty()) return;
  scale = std::max(1, scale);
  // stb_easy_font emits 4 vertices of 16 bytes per quad; about 270 bytes per character is its documented bound.
  std::vector<char> buffer(printable.size() * 300 + 64);
  unsigned char unused_color[4] = {255, 255, 255, 255};
  const int quads =
      stb_easy_font_print(0.0f, 0.0f, printable.data(), unused_color, buffer.data(), static_cast<int>(buffer.size()));
  struct Vertex {
    float x, y, z;
    unsigned char c[4];
  };
  const auto* v = reinterpret_cast<const Vertex*>(buffer.data());
  for (int q = 0; q < quads; ++q) {
    const Vertex* quad = v + q * 4;
    const float qx0 = std::min({quad[0].x, quad[1].x, quad[2].x, quad[3].x});
    const float qx1 = std::max({quad[0].x, quad[1].x, quad[2].x, quad[3].x});
    const float qy0 = std::min({quad[0].y, quad[1].y, quad[2].y, quad[3].y});
    const float qy1 = std::max({quad[0].y, quad[1].y, quad[2].y, quad[3].y});
    const int rx = x + static_cast<int>(std::lround(qx0 * scale));
    const int ry = y + static_cast<int>(std::lround(qy0 * scale));
    const int rw = static_cast<int>(std::lround((qx1 - qx0) * scale));
    const int rh = static_cast<int>(std::lround((qy1 - qy0) * scale));
    FillRect(image, rx, ry, std::max(1, rw), std::max(1, rh), color);
  }
}

int TextWidth(const std::string& text, int scale) {
  std::string printable = Printable(text);
  return stb_easy_font_width(printable.data()) * std::max(1, scale);
}

int TextHeight(const std::string& text, int scale) {
  std::string printable = Printable(text);
  return stb_easy_font_height(printable.data()) * std::max(1, scale);
}

}  // namespace gesture::image
