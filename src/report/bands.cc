#include "report/bands.h"

#include <cmath>

namespace gesture::report {

std::string_view BandName(Band band) {
  switch (band) {
    case Band::kTight: return "tight";
    case Band::kLenient: return "lenient";
    case Band::kMiss: return "miss";
  }
  return "miss";
}

std::optional<Band> BandFromName(std::string_view name) {
  if (name == "tight") return Band::kTight;
  if (name == "lenient") return Band::kLenient;
  if (name == "miss") return Band::kMiss;
  return std::nullopt;
}

Band Classify(double delta_ms, const BandLimits& limits) {
  if (delta_ms >= limits.tight_min_ms && delta_ms <= limits.tight_max_ms) return Band::kTight;
  if (std::abs(delta_ms) <= limits.lenient_abs_ms) return Band::kLenient;
  return Band::kMiss;
}

std::optional<RequiredBand> RequiredBandFromName(std::string_view name) {
  if (name == "tight") return RequiredBand::kTight;
  if (name == "lenient") return RequiredBand::kLenient;
  return std::nullopt;
}

std::string_view RequiredBandName(RequiredBand band) { return band == RequiredBand::kTight ? "tight" : "lenient"; }

bool Reaches(Band band, RequiredBand required) {
  return band == Band::kTight || (required == RequiredBand::kLenient && band == Band::kLenient);
}

}  // namespace gesture::report
