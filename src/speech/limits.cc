#include "speech/limits.h"

#include <vector>

#include "text/words.h"

namespace gesture::speech {

std::string WordForMessage(std::string_view word, size_t max_bytes) {
  if (word.size() <= max_bytes) return std::string(word);
  size_t cut = max_bytes;
  while (cut > 0 && (static_cast<unsigned char>(word[cut]) & 0xC0) == 0x80) --cut;  // not inside a code point
  return std::string(word.substr(0, cut)) + "...";
}

void CheckTextLimits(std::string_view text, const std::string& id, const Location& where) {
  const std::vector<text::TextWord> words = text::SplitWords(text);
  if (words.size() > kMaxWords) {
    throw Error(id,
                "text has " + std::to_string(words.size()) + " words; at most " + std::to_string(kMaxWords) +
                    " words are accepted in one utterance (split it into several)",
                where);
  }
  for (size_t i = 0; i < words.size(); ++i) {
    if (words[i].text.size() > kMaxWordBytes) {
      throw Error(id,
                  "word " + std::to_string(i) + " ('" + WordForMessage(words[i].text) + "') is " +
                      std::to_string(words[i].text.size()) + " bytes long; at most " + std::to_string(kMaxWordBytes) +
                      " bytes per word are accepted",
                  where);
    }
  }
}

}  // namespace gesture::speech
