// The precomputed sentence-embedding file (text/sentence_encoder.h, docs/embeddings.md "precomputed"): JSON Lines
// {"text", "embedding"} read as a model config's "sentence": {"type": "precomputed"} reads it (the reader takes
// only a path, so the bytes go through a scratch file), then looked up as the predictor encodes a sentence.
#include <vector>

#include "fuzz_support.h"
#include "text/sentence_encoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gesture::fuzz::ScratchFile file("sentences.jsonl");
  const std::string& path = file.Write(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const gesture::text::PrecomputedSentenceEncoder encoder(path);
    std::vector<float> out(static_cast<size_t>(encoder.dim()));
    for (const char* s : {"The ball was huge.", "and it rolled down the hill", ""})
      gesture::fuzz::RejectsCleanly([&] { encoder.Encode(s, out); });
  });
  return 0;
}
