// timeline.png: the review page's timeline as a still image. A title strip (emotion, predictor, mapping, band
// counts, PASS/FAIL); the word track (a box per word from onset to end, labels in two staggered rows); the
// gesture track (a bar per gesture from clip start to end in its band's colour, its clip name, the tight window
// before its word's onset shaded, and markers: word onset dashed grey, planned stroke blue, simulated stroke
// black, frame stroke magenta); dropped gestures as grey crosses on their word; the beat lane when the render has
// a beat layer (a purple stem per beat at its event, up or down by its amplitude's sign); a time axis; a legend.
//
//   image::WritePng("timeline.png", review::DrawTimeline(review::LoadRenderFolder("renders/demo")));
#pragma once

#include "image/image.h"
#include "review/review_data.h"
#include "review/timeline_layout.h"

namespace gesture::review {

struct TimelineImageParams {
  int width = 1280;    // pixels; the height follows from the number of lanes
  int text_scale = 1;  // label size (stb_easy_font, integer scale)
};

// Deterministic: the same data gives the same pixels.
image::Image DrawTimeline(const ReviewData& data, const TimelineImageParams& params = {});

}  // namespace gesture::review
