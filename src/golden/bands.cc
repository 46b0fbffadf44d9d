#include "golden/bands.h"

#include <cmath>

namespace gesture::golden {

std::string_view BandName(Band band) {
  switch (band) {
    case Band::kTight: return "tight";
    case Band::kLenient: return "lenient";
    case Band::kMiss: return "miss";
  }
  return "miss";
}

Band Classify(double delta_ms, const BandLimits& limits) {
  if (delta_ms >= limits.tight_min_ms && delta_ms <= limits.tight_max_ms) return Band::kTight;
  if (std::abs(delta_ms) <= limits.lenient_abs_ms) return Band::kLenient;
  return Band::kMiss;
}

}  // namespace gesture::golden
