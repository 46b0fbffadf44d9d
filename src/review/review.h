// Module review: a render folder's review page (review.html) and timeline still (timeline.png).
// The review outputs of a render folder: review.html (review_html.h) and timeline.png (timeline_image.h), built
// from the folder's JSON files (review_data.h). `gesture render` calls this on its staging folder before it
// commits; it can also be run on any finished render folder.
//
//   gesture::review::ReviewFiles files = gesture::review::WriteReview("renders/demo", {.mapping = "haru-basic"});
//   files.names;  // {"review.html", "timeline.png"}
#pragma once

#include <string>
#include <vector>

#include "review/review_data.h"
#include "review/review_html.h"
#include "review/timeline_image.h"

namespace gesture::review {

struct WriteParams {
  std::string mapping;  // mapping (library) name shown on the page; "" timeline.json's library path
  HtmlParams html;
  TimelineImageParams image;
};

struct ReviewFiles {
  std::vector<std::string> names;  // written into the folder, in writing order
  double html_ms = 0.0;            // load + build + write review.html
  double png_ms = 0.0;             // draw + encode + write timeline.png
};

inline constexpr const char* kReviewHtmlName = "review.html";
inline constexpr const char* kTimelinePngName = "timeline.png";

// Reads DIR's JSON files (LoadRenderFolder) and writes DIR/review.html and DIR/timeline.png atomically.
// Throws LoadRenderFolder's errors and "io.write" / "image.write".
ReviewFiles WriteReview(const std::string& dir, const WriteParams& params = {});

}  // namespace gesture::review
