#include "review/review.h"

#include <chrono>
#include <filesystem>

#include "core/file_util.h"

namespace gesture::review {

ReviewFiles WriteReview(const std::string& dir, const WriteParams& params) {
  using Clock = std::chrono::steady_clock;
  const auto ms_since = [](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  };
  const std::filesystem::path folder(dir);
  ReviewFiles files;
  auto t = Clock::now();
  const ReviewData data = LoadRenderFolder(dir, {.mapping = params.mapping});
  WriteFileAtomic((folder / kReviewHtmlName).string(), ReviewHtml(data, params.html));
  files.names.push_back(kReviewHtmlName);
  files.html_ms = ms_since(t);
  t = Clock::now();
  image::WritePng((folder / kTimelinePngName).string(), DrawTimeline(data, params.image));
  files.names.push_back(kTimelinePngName);
  files.png_ms = ms_since(t);
  return files;
}

}  // namespace gesture::review
