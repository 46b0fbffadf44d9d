// The timing rules every module shares (docs/timing-checks.md), defined here
// once: the pass/fail bands of a stroke against its word onset, and the window a stroke is searched in.
//   delta = stroke - word onset; tight: tight_min_ms <= delta <= tight_max_ms; lenient: |delta| <= lenient_abs_ms;
//   else miss.
#pragma once

#include <optional>
#include <string_view>

namespace gesture::report {

inline constexpr double kTightBandMinMs = -160.0;
inline constexpr double kTightBandMaxMs = 0.0;
inline constexpr double kLenientBandAbsMs = 500.0;

enum class Band { kTight, kLenient, kMiss };
std::string_view BandName(Band band);
// "tight" | "lenient" | "miss"; nullopt otherwise.
std::optional<Band> BandFromName(std::string_view name);

struct BandLimits {
  double tight_min_ms = kTightBandMinMs;
  double tight_max_ms = kTightBandMaxMs;
  double lenient_abs_ms = kLenientBandAbsMs;
};
Band Classify(double delta_ms, const BandLimits& limits = {});

// Which band every gesture must reach: kTight, or kLenient (tight or lenient; this is a report's summary.pass).
enum class RequiredBand { kTight, kLenient };
// "tight" | "lenient"; nullopt otherwise.
std::optional<RequiredBand> RequiredBandFromName(std::string_view name);
std::string_view RequiredBandName(RequiredBand band);
bool Reaches(Band band, RequiredBand required);

// Where a clip's stroke is looked for around the time it was planned for: from kStrokeSearchBeforeMs before to
// kStrokeSearchAfterMs after, wide enough for the actuators' tracking lag and narrow enough to stay off the
// neighbouring gestures. The scheduler checks a blend's stroke visibility in the window the timing check measures in.
inline constexpr double kStrokeSearchBeforeMs = 250.0;
inline constexpr double kStrokeSearchAfterMs = 300.0;

}  // namespace gesture::report
