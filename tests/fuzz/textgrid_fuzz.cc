// Praat TextGrid (speech/textgrid.h): any encoding, long or short form, then the words mapped onto their own text
// as `render --timings` does.
#include "fuzz_support.h"
#include "speech/textgrid.h"
#include "speech/timings.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] { (void)gesture::speech::TextGridTierNames(bytes, "fuzz.TextGrid"); });
  gesture::fuzz::RejectsCleanly([&] {
    const auto imported = gesture::speech::ParseTextGrid(bytes, "fuzz.TextGrid");
    (void)gesture::speech::ResolveTimings(imported);
  });
  return 0;
}
