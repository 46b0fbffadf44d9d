// The JSON word-timings format (docs/timings-format.md): written by `gesture speak` as words.json, read back by
// --timings FILE.
//
// Usage:
//   std::string json = gesture::speech::EncodeTimingsJson({.text = u.text, .words = u.words,
//                                                          .duration_ms = u.duration_ms(), .source = "espeak-ng"});
//   gesture::speech::WriteTimingsJson("out/words.json", doc);                     // atomic
//   ImportedTimings t = gesture::speech::ParseTimingsJson(json, "words.json");
//
// Reading also accepts seconds ("start"/"end", as Whisper writes), Azure's 100 ns ticks
// ("offsetInTicks"/"durationInTicks", or "Offset"/"Duration" numbers) and ISO-8601 durations ("PT1.25S"), and a
// bare array of words. Errors ("timings.json") name the file, the line and the field.
#pragma once

#include <string>
#include <vector>

#include "core/types.h"
#include "speech/timings.h"

namespace gesture::speech {

struct TimingsDocument {
  std::string text;
  std::vector<WordTiming> words;
  double duration_ms = 0.0;
  std::string source;  // what produced the timings ("espeak-ng voice=en-us ...", "TextGrid take1.TextGrid")
};

std::string EncodeTimingsJson(const TimingsDocument& doc);
void WriteTimingsJson(const std::string& path, const TimingsDocument& doc);

ImportedTimings ParseTimingsJson(const std::string& bytes, const std::string& file);
ImportedTimings ReadTimingsJson(const std::string& path);

}  // namespace gesture::speech
