// review.html: one self-contained page per render (inline CSS and JS, no network; the video is the relative
// file beside it). It shows the video; under it the timeline (word track, gesture bars in band colours, planned
// and measured strokes as markers, the beat lane when the render has a beat layer (review_beats.h), a cursor that
// follows playback; click to seek); the offsets table (one row per gesture, a click seeks the video to its
// stroke); the emotion / predictor / mapping / band summary, with the beats and the synchrony scores over chance
// when the files have them; and the dropped gestures with their reasons. Opened with `?selftest` the page checks itself
// once the video's metadata has loaded and writes a JSON verdict into <pre id="selftest"> (docs/review-page.md).
//
//   WriteFileAtomic("renders/demo/review.html", review::ReviewHtml(review::LoadRenderFolder("renders/demo")));
#pragma once

#include <string>
#include <string_view>

#include "review/review_data.h"

namespace gesture::review {

struct HtmlParams {
  int timeline_width = 1280;  // SVG user units of the timeline (it scales to the page width)
};

// Deterministic: the same data gives the same bytes. Every text from the inputs is HTML-escaped.
std::string ReviewHtml(const ReviewData& data, const HtmlParams& params = {});

// & < > " ' as entities (safe in element content and in quoted attributes).
std::string EscapeHtml(std::string_view text);

// Version tag of the selftest verdict's format.
inline constexpr const char* kSelftestFormat = "gesture-review-selftest/1";

}  // namespace gesture::review
