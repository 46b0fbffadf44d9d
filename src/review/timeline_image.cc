#include "review/timeline_image.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "image/draw.h"

namespace gesture::review {
namespace {

using image::Image;

constexpr Color kBackground = {255, 255, 255};
constexpr Color kText = {40, 40, 40};
constexpr Color kMutedText = {110, 110, 110};
constexpr Color kWordFill = {222, 228, 238};
constexpr Color kGestureWordFill = {184, 198, 222};
constexpr Color kWordBorder = {120, 136, 160};

int X(const TimelineLayout& l, double ms) { return static_cast<int>(std::lround(l.XOf(ms))); }

// The longest prefix of `text` (with ".." when cut) that fits in max_width pixels; "" when nothing fits.
std::string Fit(const std::string& text, int max_width, int scale) {
  if (image::TextWidth(text, scale) <= max_width) return text;
  // A prefix is never narrower than a shorter one, and ".." only widens it: none longer than the longest prefix
  // that fits can fit with "..". Found by bisection, so that a long utterance costs O(n log n), not O(n^2).
  size_t fits = 0, wider = text.size();  // TextWidth(prefix of `fits`) <= max_width < that of `wider`
  while (wider - fits > 1) {
    const size_t mid = fits + (wider - fits) / 2;
    (image::TextWidth(text.substr(0, mid), scale) <= max_width ? fits : wider) = mid;
  }
  for (size_t n = fits + 1; n-- > 1;) {
    const std::string cut = text.substr(0, n) + "..";
    if (image::TextWidth(cut, scale) <= max_width) return cut;
  }
  return "";
}

void Text(Image& img, int x, int y, const std::string& text, const Color& color, int scale, int max_width = 1 << 20) {
  const std::string fitted = Fit(text, max_width, scale);
  if (!fitted.empty()) image::DrawText(img, x, y, fitted, color, scale);
}

void VLine(Image& img, int x, int y0, int y1, const Color& color, int thickness = 1) {
  image::FillRect(img, x - thickness / 2, y0, thickness, y1 - y0, color);
}

void DashedVLine(Image& img, int x, int y0, int y1, const Color& color) {
  for (int y = y0; y < y1; y += 6) image::FillRect(img, x, y, 1, std::min(3, y1 - y), color);
}

void Border(Image& img, int x0, int y0, int x1, int y1, const Color& color) {
  image::FillRect(img, x0, y0, x1 - x0, 1, color);
  image::FillRect(img, x0, y1 - 1, x1 - x0, 1, color);
  image::FillRect(img, x0, y0, 1, y1 - y0, color);
  image::FillRect(img, x1 - 1, y0, 1, y1 - y0, color);
}

// A triangle pointing down with its tip at (x, tip_y).
void TriangleDown(Image& img, int x, int tip_y, int half_width, const Color& color) {
  for (int i = 0; i <= half_width; ++i) image::FillRect(img, x - i, tip_y - i, 2 * i + 1, 1, color);
}

void Diamond(Image& img, int x, int cy, int r, const Color& color) {
  for (int i = -r; i <= r; ++i) {
    const int w = r - std::abs(i);
    image::FillRect(img, x - w, cy + i, 2 * w + 1, 1, color);
  }
}

void Cross(Image& img, int x, int cy, int r, const Color& color) {
  image::DrawLine(img, x - r, cy - r, x + r, cy + r, color, 2);
  image::DrawLine(img, x - r, cy + r, x + r, cy - r, color, 2);
}

}  // namespace

image::Image DrawTimeline(const ReviewData& data, const TimelineImageParams& params) {
  const int s = std::max(1, params.text_scale);
  const TimelineLayout l = LayoutTimeline(data, {.width = params.width, .text_scale = s});
  Image img(l.width, l.height);
  image::FillRect(img, 0, 0, l.width, l.height, kBackground);

  // title strip: the utterance, then emotion / predictor / mapping and the band counts with a PASS/FAIL badge
  image::FillRect(img, 0, l.title_top, l.width, l.title_height, {32, 40, 48});
  const std::string badge = data.summary.pass ? "PASS" : "FAIL";
  const int badge_w = image::TextWidth(badge, s) + 12 * s;
  const int badge_x = l.width - 10 - badge_w;
  image::FillRect(img, badge_x, l.title_top + 5, badge_w, l.title_height - 10,
                  data.summary.pass ? BandColor("tight") : BandColor("miss"));
  Text(img, badge_x + 6 * s, l.title_top + l.title_height / 2 - 4 * s, badge, {255, 255, 255}, s);
  Text(img, 10, l.title_top + 5, "\"" + data.text + "\"", {240, 240, 240}, s, badge_x - 20);
  const std::string meta = "emotion " + data.emotion + "   predictor " +
                           (data.predictor.empty() ? "unknown" : data.predictor) + "   mapping " +
                           (data.mapping.empty() ? "unknown" : data.mapping) + "   " + SummaryText(data.summary);
  Text(img, 10, l.title_top + 5 + 10 * s + 2, meta, {190, 200, 212}, s, badge_x - 20);

  // track names
  Text(img, 8, l.words_top + (l.words_height - 7 * s) / 2, "words", kMutedText, s);
  Text(img, 8, l.gestures_top + l.bar_inset + (l.bar_height - 7 * s) / 2, "gestures", kMutedText, s);

  // word track: boxes, labels staggered in two rows, each cut before the next label of its row
  const std::vector<bool> has_gesture = WordsWithGesture(data);
  for (size_t i = 0; i < data.words.size(); ++i) {
    const ReviewWord& w = data.words[i];
    const int x0 = X(l, w.start_ms);
    const int x1 = std::max(x0 + 2, X(l, w.end_ms));
    image::FillRect(img, x0, l.words_top, x1 - x0, l.words_height, has_gesture[i] ? kGestureWordFill : kWordFill);
    Border(img, x0, l.words_top, x1, l.words_top + l.words_height, kWordBorder);
    const int row = static_cast<int>(i % 2);
    const int next = i + 2 < data.words.size() ? X(l, data.words[i + 2].start_ms) : l.width;
    const int label_y = l.labels_top + row * l.label_row;
    image::FillRect(img, x0, label_y, 1, l.words_top - label_y, kWordBorder);  // tie the label to its box
    Text(img, x0 + 3, label_y + 1, w.text, has_gesture[i] ? kText : kMutedText, s, next - x0 - 6);
  }
  for (const ReviewDropped& d : data.dropped) {
    Cross(img, X(l, d.word_onset_ms), l.words_top + l.words_height + 5, 3, kDroppedColor);
  }

  // gesture track: tight windows behind, bars, clip names, markers on top
  for (const ReviewGesture& g : data.gestures) {
    const int top = l.LaneTop(g.lane);
    const int x0 = X(l, g.word_onset_ms + data.bands.tight_min_ms);
    const int x1 = X(l, g.word_onset_ms + data.bands.tight_max_ms);
    image::FillRect(img, x0, top + 2, std::max(1, x1 - x0), l.lane_height - 4, kTightWindowColor);
  }
  for (const ReviewGesture& g : data.gestures) {
    const int top = l.LaneTop(g.lane) + l.bar_inset;
    const int x0 = X(l, g.start_ms);
    const int x1 = std::max(x0 + 2, X(l, g.end_ms));
    const Color band = BandColor(g.band);
    image::FillRect(img, x0, top, x1 - x0, l.bar_height, Lighten(band, 0.6));
    Border(img, x0, top, x1, top + l.bar_height, band);
    Text(img, x0 + 4, top + (l.bar_height - 7 * s) / 2, g.clip, kText, s, x1 - x0 - 8);
  }
  for (const ReviewGesture& g : data.gestures) {
    const int lane_top = l.LaneTop(g.lane);
    const int bar_top = lane_top + l.bar_inset;
    const int bar_bottom = bar_top + l.bar_height;
    DashedVLine(img, X(l, g.word_onset_ms), l.words_top + l.words_height, lane_top + l.lane_height, kOnsetColor);
    const int xp = X(l, g.planned_stroke_ms);
    VLine(img, xp, bar_top - 2, bar_bottom + 2, kPlannedColor, 2);
    TriangleDown(img, xp, bar_top - 2, 4 * s, kPlannedColor);
    if (g.sim_stroke_ms) {
      const int xs = X(l, *g.sim_stroke_ms);
      VLine(img, xs, bar_top, bar_bottom, kSimColor, 2);
      image::FillRect(img, xs - 3, bar_bottom, 6, 4, kSimColor);
    }
    if (g.frame_stroke_ms) {
      const int xf = X(l, *g.frame_stroke_ms);
      VLine(img, xf, bar_top + 3, bar_bottom - 3, kFrameColor, 1);
      Diamond(img, xf, bar_bottom + 3, 3 * s, kFrameColor);
    }
  }

  // beat lane: a zero line and a stem per beat at its event, up for a positive amplitude, down for a negative one,
  // its length relative to the largest |amplitude|
  if (data.HasBeatLane()) {
    Text(img, 8, l.beats_mid() - 7 * s / 2, "beats", kMutedText, s);
    image::FillRect(img, l.plot_left, l.beats_mid(), l.plot_right - l.plot_left + 1, 1, kBeatBaseColor);
    const double max_abs = MaxAbsBeatAmplitude(data.beats);
    for (const ReviewBeat& b : data.beats) {
      const int x = X(l, b.time_ms);
      const int tip = l.beats_mid() - static_cast<int>(std::lround(l.BeatTick(b.amplitude, max_abs)));
      VLine(img, x, std::min(tip, l.beats_mid()), std::max(tip, l.beats_mid()) + 1, kBeatColor, 2);
      Diamond(img, x, tip, 2, kBeatColor);
    }
  }

  // time axis
  image::FillRect(img, l.plot_left, l.axis_top, l.plot_right - l.plot_left + 1, 1, kText);
  const double step = TickStepMs(l.duration_ms, l.plot_right - l.plot_left);
  for (double t = 0.0; t <= l.duration_ms + 1e-6; t += step / 5.0) {
    const bool major = std::fmod(std::round(t / (step / 5.0)), 5.0) == 0.0;
    VLine(img, X(l, t), l.axis_top, l.axis_top + (major ? 6 : 3), kText);
    if (major) {
      const std::string label = FormatAxisSeconds(t, step);
      Text(img, X(l, t) - image::TextWidth(label, s) / 2, l.axis_top + 9, label, kText, s);
    }
  }

  // legend
  int x = l.plot_left;
  const int y = l.legend_top;
  auto item = [&](const std::string& label, auto&& swatch) {
    swatch(x, y);
    image::DrawText(img, x + 16, y, label, kText, s);
    x += 16 + image::TextWidth(label, s) + 18;
  };
  for (const char* band : {"tight", "lenient", "miss"}) {
    item(band, [&](int sx, int sy) {
      image::FillRect(img, sx, sy - 1, 12, 9 * s, Lighten(BandColor(band), 0.6));
      Border(img, sx, sy - 1, sx + 12, sy - 1 + 9 * s, BandColor(band));
    });
  }
  item("tight window", [&](int sx, int sy) { image::FillRect(img, sx, sy - 1, 12, 9 * s, kTightWindowColor); });
  item("word onset", [&](int sx, int sy) { DashedVLine(img, sx + 6, sy - 2, sy + 9 * s, kOnsetColor); });
  item("planned stroke", [&](int sx, int sy) {
    TriangleDown(img, sx + 6, sy + 3, 4, kPlannedColor);
    VLine(img, sx + 6, sy + 3, sy + 9 * s, kPlannedColor, 2);
  });
  item("sim stroke", [&](int sx, int sy) { VLine(img, sx + 6, sy - 1, sy + 8 * s, kSimColor, 2); });
  item("frame stroke", [&](int sx, int sy) { Diamond(img, sx + 6, sy + 3, 4, kFrameColor); });
  item("dropped", [&](int sx, int sy) { Cross(img, sx + 6, sy + 3, 3, kDroppedColor); });
  if (data.HasBeatLane()) {
    item("beat (+ up, - down)", [&](int sx, int sy) {
      VLine(img, sx + 6, sy, sy + 8 * s, kBeatColor, 2);
      Diamond(img, sx + 6, sy, 2, kBeatColor);
    });
  }
  return img;
}

}  // namespace gesture::review
