// The review page's readers (review/review_data.h, docs/review-page.md): the input is read in turn as a render's
// words.json, prediction.json, timeline.json and timing.json, the other three being a small real render's, parsed
// as LoadRenderFolder parses each, joined by ReviewDataFromJson and drawn as the page.
#include "../review/review_fixture.h"
#include "core/json_util.h"
#include "fuzz_support.h"
#include "review/review_data.h"
#include "review/review_html.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using gesture::review::RenderJson;
  static const RenderJson real = gesture::review::testing::SmallRender();
  const std::string text = gesture::fuzz::Bytes(data, size);
  nlohmann::json doc;
  try {
    doc = gesture::ParseJsonText(text, "fuzz.json", "review.input");
  } catch (const gesture::Error&) {
    return 0;
  }
  for (nlohmann::json RenderJson::*slot : {&RenderJson::words, &RenderJson::prediction, &RenderJson::timeline,
                                           &RenderJson::timing}) {
    RenderJson in = real;
    in.*slot = doc;
    gesture::fuzz::RejectsCleanly([&] {
      const auto review = gesture::review::ReviewDataFromJson(in);
      (void)gesture::review::ReviewHtml(review);
    });
  }
  return 0;
}
