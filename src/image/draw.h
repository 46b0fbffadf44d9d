// Drawing on Image for labelled stills (contact sheets, timelines): filled rectangles, lines and ASCII text
// (stb_easy_font's built-in bitmap font, scaled by an integer factor; about 6 px per character at scale 1,
// 7 px line height). Everything is clipped to the image, so callers need not check bounds.
//
//   image::Image sheet(640, 480);
//   image::FillRect(sheet, 0, 0, 640, 20, {40, 40, 40});
//   image::DrawText(sheet, 4, 6, "joy / high", {255, 255, 255}, 2);
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "image/image.h"

namespace gesture::image {

using Rgb = std::array<uint8_t, 3>;

void FillRect(Image& image, int x, int y, int width, int height, const Rgb& color);
// A line of `thickness` pixels from (x0, y0) to (x1, y1), inclusive.
void DrawLine(Image& image, int x0, int y0, int x1, int y1, const Rgb& color, int thickness = 1);
// Text with its top-left corner at (x, y); characters outside ASCII 32..126 are drawn as '?'.
void DrawText(Image& image, int x, int y, const std::string& text, const Rgb& color, int scale = 1);
// Width and height in pixels that DrawText covers for this text and scale.
int TextWidth(const std::string& text, int scale = 1);
int TextHeight(const std::string& text, int scale = 1);

}  // namespace gesture::image
