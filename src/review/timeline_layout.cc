#include "review/timeline_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/format.h"
#include "report/timing_report.h"

namespace gesture::review {

double TimelineLayout::XOf(double ms) const { return plot_left + (plot_right - plot_left) * (ms / duration_ms); }

int TimelineLayout::tracks_bottom() const { return beats_top + beats_height; }

double TimelineLayout::BeatTick(double amplitude, double max_abs_amplitude) const {
  const double reach = beats_height / 2.0 - 2.0;
  const double length = max_abs_amplitude > 0.0 ? std::fabs(amplitude) / max_abs_amplitude * reach : reach;
  return std::copysign(std::max(2.0, length), amplitude);
}

TimelineLayout LayoutTimeline(const ReviewData& data, const LayoutParams& params) {
  const int s = std::max(1, params.text_scale);
  const int line = 10 * s;  // stb_easy_font is ~7 px tall per scale step; leave room
  TimelineLayout l;
  l.width = std::max(320, params.width);
  l.duration_ms = std::max(1.0, data.duration_ms);
  l.plot_left = 16 + 9 * 6 * s;  // room for the track names ("gestures")
  l.plot_right = l.width - 16;
  l.title_top = 0;
  l.title_height = 2 * line + 8;
  l.labels_top = l.title_height + 6;
  l.label_row = line;
  l.words_top = l.labels_top + 2 * l.label_row + 2;
  l.words_height = 14 * s;
  l.gestures_top = l.words_top + l.words_height + 12;
  l.lane_height = 30 * s;
  l.bar_inset = 8 * s;
  l.bar_height = 14 * s;
  l.lanes = std::max(1, data.lanes);
  l.beats_top = l.gestures_top + l.lanes * l.lane_height;
  l.beats_height = data.HasBeatLane() ? l.lane_height : 0;
  l.axis_top = l.tracks_bottom() + 6;
  l.legend_top = l.axis_top + line + 14;
  l.height = l.legend_top + line + 10;
  return l;
}

Color BandColor(const std::string& band) {
  if (band == "tight") return {46, 157, 74};
  if (band == "lenient") return {224, 160, 32};
  if (band == "miss") return {208, 48, 48};
  return {138, 138, 138};
}

Color Lighten(const Color& color, double amount) {
  Color out{};
  for (size_t i = 0; i < 3; ++i) {
    out[i] = static_cast<uint8_t>(std::lround(color[i] + (255.0 - color[i]) * std::clamp(amount, 0.0, 1.0)));
  }
  return out;
}

std::string CssColor(const Color& color) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", color[0], color[1], color[2]);
  return buf;
}

std::string SummaryText(const report::TimingSummary& summary) {
  return std::to_string(summary.gestures) + (summary.gestures == 1 ? " gesture: " : " gestures: ") +
         std::to_string(summary.tight) + " tight, " + std::to_string(summary.lenient) + " lenient, " +
         std::to_string(summary.miss) + " miss, " + (summary.pass ? "PASS" : "FAIL");
}

std::string FormatMs(std::optional<double> ms) {
  if (!ms) return "-";
  // -0.04 would print "-0.0"
  return FormatFixed(std::fabs(*ms) < 0.05 ? 0.0 : *ms, 1);
}

double MaxAbsBeatAmplitude(const std::vector<report::TimelineBeat>& beats) {
  double out = 0.0;
  for (const report::TimelineBeat& b : beats) out = std::max(out, std::fabs(b.amplitude));
  return out;
}

std::string ScoreWithChance(double score, double chance) {
  const auto round3 = [](double x) { return std::round(x * 1000.0) / 1000.0; };
  return FormatFixed(round3(score), 3) + " (chance " + FormatFixed(round3(chance), 3) + ", lift " +
         FormatSignedFixed(report::LiftOverChance(score, chance), 3) + ")";
}

std::string FormatAxisSeconds(double ms, double step_ms) {
  const int decimals = step_ms >= 1000.0 ? 0 : (step_ms >= 100.0 && std::fmod(step_ms, 100.0) == 0.0) ? 1 : 2;
  return FormatFixed(ms / 1000.0, decimals) + " s";
}

double TickStepMs(double duration_ms, int plot_width) {
  // at least ~70 px between labelled ticks
  const double min_step = duration_ms * 70.0 / std::max(1, plot_width);
  for (const double step : {100.0, 250.0, 500.0, 1000.0, 2000.0, 5000.0, 10000.0, 20000.0, 30000.0, 60000.0}) {
    if (step >= min_step) return step;
  }
  return 120000.0;
}

}  // namespace gesture::review
