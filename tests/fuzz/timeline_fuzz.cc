// A render's timeline.json (report/timeline_file.h, docs/timeline-format.md): read as the review page and
// `gesture review` read it.
#include "fuzz_support.h"
#include "report/timeline_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] { (void)gesture::report::ParseTimelineFile(text, "timeline.json"); });
  return 0;
}
