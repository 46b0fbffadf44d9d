// BEAT2 sem annotation (train/beat2.h, docs/beat2-reader.md): parsed, then used to label a fixed row of words as
// the dataset reader does.
#include <vector>

#include "fuzz_support.h"
#include "train/beat2.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    std::vector<gesture::train::DataIssue> issues;
    const auto segments = gesture::train::ParseSem(text, "fuzz.txt", issues);
    std::vector<gesture::train::LabelledWord> words;
    for (int i = 0; i < 40; ++i) words.push_back({.word = "w", .start_s = 0.4 * i, .end_s = 0.4 * i + 0.3});
    gesture::train::LabelWords(words, segments);
    for (const auto& issue : issues) (void)issue.Format();
  });
  return 0;
}
