// The geometry and colours the review page's timeline (SVG) and timeline.png share: one time axis from 0 to the
// end of the audio, a word track, a gesture track with one row per lane, the beat lane when the render has a beat
// layer, and the axis below.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "review/review_data.h"

namespace gesture::review {

using Color = std::array<uint8_t, 3>;

struct TimelineLayout {
  int width = 0;
  int height = 0;
  int plot_left = 0;   // x of t = 0
  int plot_right = 0;  // x of t = duration_ms
  double duration_ms = 1.0;
  int title_top = 0, title_height = 0;
  int words_top = 0, words_height = 0;    // word boxes
  int labels_top = 0, label_row = 0;      // two staggered rows of word labels above the boxes
  int gestures_top = 0, lane_height = 0;  // lane i spans [gestures_top + i*lane_height, ... + lane_height)
  int lanes = 1;
  int bar_inset = 0;  // bar top inside its lane
  int bar_height = 0;
  int beats_top = 0;     // the beat lane, under the gesture lanes: [beats_top, beats_top + beats_height)
  int beats_height = 0;  // 0 when the render has no beat layer (no lane)
  int axis_top = 0;      // axis line; tick labels below
  int legend_top = 0;

  double XOf(double ms) const;  // unclamped
  int LaneTop(int lane) const { return gestures_top + lane * lane_height; }
  int tracks_bottom() const;  // bottom of the last lane (the beat lane when there is one)
  int beats_mid() const { return beats_top + beats_height / 2; }  // the beat lane's baseline
  // A beat's tick from the baseline in pixels, by its amplitude relative to the largest |amplitude| of the
  // render: positive (up) for a positive amplitude, negative (down) for a negative one; at least 2 px long.
  double BeatTick(double amplitude, double max_abs_amplitude) const;
};

struct LayoutParams {
  int width = 1280;
  int text_scale = 1;  // stb_easy_font scale of labels (PNG); the SVG scales its font sizes the same way
};

TimelineLayout LayoutTimeline(const ReviewData& data, const LayoutParams& params = {});

// Band colours ("" = not measured).
Color BandColor(const std::string& band);
// `color` mixed with white: 0 = color, 1 = white.
Color Lighten(const Color& color, double amount);
std::string CssColor(const Color& color);  // "#rrggbb"

inline constexpr Color kPlannedColor = {32, 96, 208};  // planned stroke
inline constexpr Color kSimColor = {20, 20, 20};       // stroke measured in the simulation
inline constexpr Color kFrameColor = {192, 32, 144};   // stroke measured from the frames
inline constexpr Color kOnsetColor = {110, 110, 110};  // word onset
inline constexpr Color kDroppedColor = {150, 150, 150};
inline constexpr Color kTightWindowColor = {214, 240, 214};  // where a tight stroke would land
inline constexpr Color kBeatColor = {106, 79, 176};          // a beat of the beat layer
inline constexpr Color kBeatBaseColor = {200, 200, 200};     // the beat lane's zero line

// "3 gestures: 2 tight, 1 lenient, 0 miss, PASS" (FAIL when summary.pass is not: a gesture missed the lenient
// band, or the delivered video failed its check).
std::string SummaryText(const report::TimingSummary& summary);
// Milliseconds with one decimal ("-80.7"); "-" for null.
std::string FormatMs(std::optional<double> ms);
// The largest |amplitude| of the beats (0 when there are none).
double MaxAbsBeatAmplitude(const std::vector<report::TimelineBeat>& beats);
// A synchrony score with its chance level and the lift over it, from the figures as timing.json holds them
// (0.001), so the three add up: "0.652 (chance 0.543, lift +0.109)".
std::string ScoreWithChance(double score, double chance);
// Seconds on the axis: "1.5 s".
std::string FormatAxisSeconds(double ms, double step_ms);

// Tick spacing of the time axis for this many ms per pixel: 100, 250, 500, 1000, 2000, ... ms.
double TickStepMs(double duration_ms, int plot_width);

}  // namespace gesture::review
