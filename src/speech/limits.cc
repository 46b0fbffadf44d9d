#include "speech/limits.h"

#include <vector>

#include "core/utf8.h"
#include "text/words.h"

namespace gesture::speech {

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
                  "word " + std::to_string(i) + " ('" + ShortenForMessage(words[i].text, kMessageWordBytes) + "') is " +
                      std::to_string(words[i].text.size()) + " bytes long; at most " + std::to_string(kMaxWordBytes) +
                      " bytes per word are accepted",
                  where);
    }
  }
}

}  // namespace gesture::speech
