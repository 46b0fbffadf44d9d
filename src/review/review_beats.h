// The beat layer on the review page (review_html.h): the timeline's beat lane as SVG, the CSS it needs, and the
// summary's beat and synchrony rows. A render without a beat layer gets none of them, so its page stays the page
// it had before the layer.
//
//   h += BeatLaneSvg(data, layout);   // inside the timeline's <svg>, under the gesture lanes
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "review/review_data.h"
#include "review/timeline_layout.h"

namespace gesture::review {

// A beat's tooltip, HTML-escaped: "beat at 310.5 ms (commanded 227.5 ms): neck_pitch +0.052 rad (neck_roll
// +0.026), onset, strength 0.35, on &#39;climbed&#39;" ("in a pause" for word_index -1).
std::string BeatTitle(const ReviewBeat& beat, const std::vector<ReviewWord>& words);

// The lane's track name, its zero line, and one <g class="beat"> per beat at its event: a stem from the zero line
// (up for a positive amplitude, down for a negative one, TimelineLayout::BeatTick), a dot at its tip, a hit area
// for the tooltip, and BeatTitle. "" without a beat lane.
std::string BeatLaneSvg(const ReviewData& data, const TimelineLayout& layout);

// The lane's and its legend swatch's CSS; "" without a beat lane.
std::string BeatLaneCss(const ReviewData& data);

// The summary's rows (term, HTML value), each only when its file has it: "beat layer" (timeline.json's lag and
// suppressed count), "beats" (timing.json's count and rate), "Beat Consistency" and "BeatAlign" with their chance
// level and lift (only with the chance level: files written before it show neither).
std::vector<std::pair<std::string, std::string>> BeatSummaryRows(const ReviewData& data);

}  // namespace gesture::review
