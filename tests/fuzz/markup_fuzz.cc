// Gesture marks in a text (text/markup.h, docs/markup.md): parsed as `--text` is, then each override's position
// mapped back to a line and column as the errors that name a mark do.
#include "fuzz_support.h"
#include "text/markup.h"
#include "text/words.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto marked = gesture::text::ParseMarkup(text, {.source = "fuzz.txt"});
    (void)gesture::text::SplitWords(marked.text);
    for (const auto& o : marked.overrides) (void)gesture::text::GestureActionName(o.action);
  });
  (void)gesture::text::PositionOf(text, size / 2);
  return 0;
}
