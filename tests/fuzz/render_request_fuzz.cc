// The body of the studio's POST /api/render (studio/render_request.h, docs/studio.md "API"): parsed as the
// server parses a request body and checked field by field, its paths resolved through the studio's PathPolicy
// over the data root, then turned into the pipeline job it would queue. No server runs.
#include "core/json_util.h"
#include "core/paths.h"
#include "fuzz_support.h"
#include "studio/path_policy.h"
#include "studio/render_request.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gesture::studio::PathPolicy paths({gesture::DataRoot()});
  const std::string body = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto request =
        gesture::studio::ParseRenderRequest(gesture::ParseJsonText(body, "request body", "studio.json"), paths);
    (void)gesture::studio::RenderRequestToJson(request).dump();
    (void)gesture::studio::ToRenderJob(request, "renders/studio/1");
  });
  return 0;
}
