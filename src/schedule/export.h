// Timeline exports: JSON (docs/timeline-format.md), BML 1.0 (gestures with sync-point references to word marks
// of a <speech> block) and WebVTT captions (one cue per word; gesture words name their clip).
//
// Usage:
//   gesture::WriteFileAtomic(dir + "/timeline.json", gesture::schedule::TimelineToJsonText(timeline));
//   gesture::WriteFileAtomic(dir + "/timeline.bml", gesture::schedule::TimelineToBml(timeline));
//   gesture::WriteFileAtomic(dir + "/captions.vtt", gesture::schedule::TimelineToWebVtt(timeline));
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "schedule/timeline.h"

namespace gesture::schedule {

nlohmann::ordered_json TimelineToJson(const Timeline& timeline);  // keys in the documented order
std::string TimelineToJsonText(const Timeline& timeline);         // 2-space indented, trailing newline
std::string TimelineToBml(const Timeline& timeline);
std::string TimelineToWebVtt(const Timeline& timeline);

// "00:01:02.345" (WebVTT timestamp) from milliseconds; negative times clamp to 0.
std::string VttTimestamp(double ms);

}  // namespace gesture::schedule
