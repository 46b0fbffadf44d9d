// Size limits of the speech module's inputs: imported timings files (TextGrid, JSON, MFA JSON) and texts to
// synthesize. Each is checked before the work that grows with it, and refused with an Error naming the size and
// the limit (docs/timings-format.md "Limits", docs/errors.md).
//
// Usage:
//   gesture::speech::CheckTextLimits(text, "speech.text", {.field = "text"});  // before synthesizing
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "core/error.h"

namespace gesture::speech {

// Words in one utterance: imported word entries (silences excluded) and text::SplitWords words of a text to
// speak. About an hour of speech; the stages after speech (prediction, scheduling, simulation) grow with it.
inline constexpr size_t kMaxWords = 10000;
// Bytes of one word: an imported word's label, or one text::SplitWords word of a text to speak.
inline constexpr size_t kMaxWordBytes = 256;
// Bytes of one timings file (TextGrid, JSON, MFA JSON).
inline constexpr size_t kMaxTimingsFileBytes = size_t{64} << 20;  // 64 MiB
// Slack for float rounding when comparing times: a word may end this much after the file's end, and start this
// much before the previous word ends (the file's times are rounded to 1 ms or coarser by most tools).
inline constexpr double kTimingToleranceMs = 1.0;
// Bytes of a word quoted in a message (ShortenForMessage).
inline constexpr size_t kMessageWordBytes = 40;

// Refuses text (Error `id` at `where`) with more than kMaxWords words or a word longer than kMaxWordBytes bytes.
void CheckTextLimits(std::string_view text, const std::string& id, const Location& where);

}  // namespace gesture::speech
