#include "review/review_beats.h"

#include <algorithm>

#include "core/format.h"
#include "review/review_html.h"

namespace gesture::review {
namespace {

// SVG coordinates to 0.1, as the rest of the timeline.
std::string Coord(double v) { return FormatMs(v); }

// BeatTitle with the beat's word looked up: nullptr when no word has its index.
std::string BeatTitleOn(const ReviewBeat& b, const ReviewWord* word) {
  std::string t = "beat at " + FormatMs(b.time_ms) + " ms (commanded " + FormatMs(b.commanded_ms) +
                  " ms): " + EscapeHtml(b.joint) + " " + FormatSignedFixed(b.amplitude, 3) + " rad";
  std::string others;
  for (const auto& [joint, value] : b.joints) {
    if (joint != b.joint)
      others += (others.empty() ? "" : ", ") + EscapeHtml(joint) + " " + FormatSignedFixed(value, 3);
  }
  if (!others.empty()) t += " (" + others + ")";
  t += ", " + EscapeHtml(b.source) + ", strength " + FormatFixed(b.strength, 2) + ", ";
  if (b.word_index < 0) return t + "in a pause";
  if (word) return t + "on &#39;" + EscapeHtml(word->text) + "&#39;";
  return t + "on word " + std::to_string(b.word_index);
}

}  // namespace

std::string BeatTitle(const ReviewBeat& b, const std::vector<ReviewWord>& words) {
  const auto word =
      std::find_if(words.begin(), words.end(), [&](const ReviewWord& w) { return w.index == b.word_index; });
  return BeatTitleOn(b, word != words.end() ? &*word : nullptr);
}

std::string BeatLaneSvg(const ReviewData& data, const TimelineLayout& l) {
  if (!data.HasBeatLane()) return "";
  const int mid = l.beats_mid();
  std::string h = "<text class=\"track-name\" x=\"8\" y=\"" + std::to_string(mid + 4) + "\">beats</text>\n";
  h += "<line class=\"beat-base\" x1=\"" + std::to_string(l.plot_left) + "\" x2=\"" + std::to_string(l.plot_right) +
       "\" y1=\"" + std::to_string(mid) + "\" y2=\"" + std::to_string(mid) + "\"/>\n";
  const double max_abs = MaxAbsBeatAmplitude(data.beats);
  const WordByIndex words(data.words);
  for (const ReviewBeat& b : data.beats) {
    const std::string x = Coord(l.XOf(b.time_ms));
    const std::string tip = Coord(mid - l.BeatTick(b.amplitude, max_abs));
    h += "<g class=\"beat\" data-time-ms=\"" + Coord(b.time_ms) + "\"><title>" +
         BeatTitleOn(b, words.Find(b.word_index)) + "</title>";
    h += "<rect class=\"beat-hit\" x=\"" + Coord(l.XOf(b.time_ms) - 4) + "\" y=\"" + std::to_string(l.beats_top) +
         "\" width=\"8\" height=\"" + std::to_string(l.beats_height) + "\"/>";
    h += "<line x1=\"" + x + "\" x2=\"" + x + "\" y1=\"" + std::to_string(mid) + "\" y2=\"" + tip + "\"/>";
    h += "<circle cx=\"" + x + "\" cy=\"" + tip + "\" r=\"2.5\"/></g>\n";
  }
  return h;
}

std::string BeatLaneCss(const ReviewData& data) {
  if (!data.HasBeatLane()) return "";
  return "svg .beat-base { stroke: #c8c8c8; }\n"
         "svg .beat line { stroke: " +
         CssColor(kBeatColor) + "; stroke-width: 2; } svg .beat circle { fill: " + CssColor(kBeatColor) +
         "; } svg .beat-hit { fill: transparent; }\n"
         ".legend .l-beat { background: " +
         CssColor(kBeatColor) + "; width: 3px; }\n";
}

std::vector<std::pair<std::string, std::string>> BeatSummaryRows(const ReviewData& data) {
  std::vector<std::pair<std::string, std::string>> rows;
  if (data.beat_layer) {
    rows.emplace_back("beat layer", "each beat commanded " + FormatMs(data.beat_layer->lag_ms) +
                                        " ms before its event (actuator lag); " +
                                        std::to_string(data.beat_layer->suppressed) +
                                        " events skipped inside iconic gestures");
  }
  if (!data.summary.sync) return rows;
  const report::SyncSummary& y = *data.summary.sync;
  if (y.beats) {
    rows.emplace_back("beats",
                      std::to_string(*y.beats) +
                          (y.beats_per_second ? " (" + FormatFixed(*y.beats_per_second, 2) + " per second)" : ""));
  }
  if (y.beat_consistency && y.beat_consistency_control)
    rows.emplace_back("Beat Consistency", ScoreWithChance(*y.beat_consistency, *y.beat_consistency_control));
  if (y.beat_align && y.beat_align_control)
    rows.emplace_back("BeatAlign", ScoreWithChance(*y.beat_align, *y.beat_align_control));
  return rows;
}

}  // namespace gesture::review
