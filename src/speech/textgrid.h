// Praat TextGrid reading: the word tier of a text TextGrid, long ("xmin = 0") or short (values only) form,
// encoded as UTF-8 (with or without BOM) or UTF-16 LE/BE (BOM, or detected from the zero bytes of the ASCII
// header). Text that is not strictly valid UTF-8 (Latin-1 included) is refused: "textgrid.encoding", naming the
// byte, the line and, inside a string, the field.
//
// Usage:
//   ImportedTimings t = gesture::speech::ReadTextGrid("tests/data/beat2/2_scott_0_1_1.TextGrid");
//
// The tier is the IntervalTier named params.tier_name (case-insensitive; default "words"), else the first
// IntervalTier. Silences are dropped: intervals whose text is empty or blank, has no word characters, or is a
// silence marker (sil, sp, spn, <sil>, <sp>, <p:>, <eps>). Errors ("textgrid.syntax", "textgrid.interval",
// "textgrid.time" (a time outside [0, kMaxTimingSeconds]), "textgrid.tier", "textgrid.encoding") name the file
// and line; then CheckImportedTimings (timings.h) refuses no words, overlaps, words past the grid's or the word
// tier's xmax, and input over the limits (limits.h).
#pragma once

#include <string>
#include <vector>

#include "speech/timings.h"

namespace gesture::speech {

struct TextGridParams {
  std::string tier_name = "words";
};

// Decodes the bytes of a TextGrid file to UTF-8 (see above; invalid UTF-8 is refused). `file` names the source in
// errors.
std::string DecodeTextGridBytes(const std::string& bytes, const std::string& file);

// True when the decoded text starts with Praat's `File type = "ooTextFile"` header (either form).
bool LooksLikeTextGrid(const std::string& bytes);

ImportedTimings ParseTextGrid(const std::string& bytes, const std::string& file, const TextGridParams& params = {});
ImportedTimings ReadTextGrid(const std::string& path, const TextGridParams& params = {});

// Names of all tiers in file order (for messages and tests).
std::vector<std::string> TextGridTierNames(const std::string& bytes, const std::string& file);

}  // namespace gesture::speech
