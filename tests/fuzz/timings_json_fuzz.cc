// Word timings JSON (speech/timings_json.h, docs/timings-format.md), including Whisper/Azure variants and MFA
// JSON (speech/mfa_json.h), through the same content dispatch as `--timings FILE`, then mapped onto their text.
#include "fuzz_support.h"
#include "speech/timings.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto imported = gesture::speech::ParseTimingsFile(bytes, "fuzz.json");
    (void)gesture::speech::ResolveTimings(imported);
  });
  return 0;
}
