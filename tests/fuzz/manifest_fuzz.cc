// A batch manifest (batch/manifest.h, docs/batch.md): JSON Lines parsed as `gesture batch` reads one, its
// relative paths resolved against the repository's tests/data folder (so the shipped fixtures exist), then each
// item's settings recorded as a render folder records them.
#include "batch/manifest.h"
#include "core/paths.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = gesture::DataPath("tests/data/fuzz.jsonl");
  const std::string text = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto manifest = gesture::batch::ParseManifest(text, path);
    for (const auto& item : manifest.items) (void)item.Spec().dump();
  });
  return 0;
}
