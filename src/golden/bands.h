// The timing bands of docs/timing-checks.md (after ../shared/docs/timing.md), defined once and GL-free:
// delta = stroke - word onset; tight: tight_min_ms <= delta <= tight_max_ms, lenient: |delta| <= lenient_abs_ms,
// else miss. check (which measures strokes) and golden (which reads timing.json back) both use this rule.
#pragma once

#include <string_view>

namespace gesture::golden {

enum class Band { kTight, kLenient, kMiss };
std::string_view BandName(Band band);

struct BandLimits {
  double tight_min_ms = -160.0;
  double tight_max_ms = 0.0;
  double lenient_abs_ms = 500.0;
};
Band Classify(double delta_ms, const BandLimits& limits = {});

}  // namespace gesture::golden
