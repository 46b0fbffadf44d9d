// The GWVC word-vector cache (text/word_vectors.h, docs/embeddings.md): header and tables parsed from bytes, then
// looked up as the predictor does (a dim()-sized buffer, EmbedWord on a few words that exercise each rule).
#include <vector>

#include "fuzz_support.h"
#include "text/word_vectors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto vectors = gesture::text::ParseVectorCache(bytes, "fuzz.bin");
    std::vector<float> out(static_cast<size_t>(vectors.dim()));
    for (const char* w : {"the", "a", "don't", "well-known", "zzz", ""})
      (void)gesture::text::EmbedWord(vectors, w, out);
    if (vectors.size() > 0) (void)vectors.Find(vectors.word(vectors.size() - 1));
  });
  return 0;
}
