// gesture review: (re)writes review.html and timeline.png for an existing render folder (review/review.h), e.g.
// one without a review page, or one whose timing.json was produced elsewhere.
#include <cstdio>

#include "cli/command.h"
#include "cli/usage_error.h"
#include "review/review.h"

namespace gesture::cli {
namespace {

struct ReviewOptions {
  std::string dir;
  std::string mapping;
};

void AddReviewOptions(CLI::App& command, ReviewOptions& o) {
  command.description(
      "Write review.html and timeline.png into a render folder from its words.json, prediction.json,\n"
      "timeline.json and timing.json (every `gesture render` already does this). Format: docs/review-page.md.");
  RequireExistingFolder(command.add_option("DIR", o.dir, "Render folder")->required());
  command.add_option("--mapping", o.mapping, "Mapping name shown on the page (default: timeline.json's library)");
}

void RunReview(const ReviewOptions& o) {
  const review::ReviewFiles files = review::WriteReview(o.dir, {.mapping = o.mapping});
  std::printf("wrote %s/%s (%.1f ms) and %s/%s (%.1f ms)\n", o.dir.c_str(), review::kReviewHtmlName, files.html_ms,
              o.dir.c_str(), review::kTimelinePngName, files.png_ms);
}

const Registrar kRegistrar("review", "(re)write review.html and timeline.png of a render folder", &AddReviewOptions,
                           &RunReview);

}  // namespace
}  // namespace gesture::cli
