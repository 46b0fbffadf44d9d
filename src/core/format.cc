#include "core/format.h"

#include <cmath>
#include <cstdio>

namespace gesture {
namespace {

// One printf conversion of `v` with `precision`; a result longer than the stack buffer (a "%f" of 1e300 has 301
// integer digits) is printed again into a string of its length.
std::string Print(const char* format, int precision, double v) {
  char buffer[64];
  const int n = std::snprintf(buffer, sizeof buffer, format, precision, v);
  if (n < 0) return {};
  if (static_cast<size_t>(n) < sizeof buffer) return std::string(buffer, static_cast<size_t>(n));
  std::string out(static_cast<size_t>(n), '\0');
  std::snprintf(out.data(), out.size() + 1, format, precision, v);
  return out;
}

// Past this magnitude "%f" would write every integer digit (309 of them for 1e308, in an error message about a
// hostile input); no time, size or score the program writes comes near it (1e15 ms is 31 700 years).
constexpr double kLargestFixed = 1e15;

bool TooLargeForFixed(double v) { return std::isfinite(v) && std::fabs(v) >= kLargestFixed; }

}  // namespace

std::string FormatNumber(double v, int significant_digits) { return Print("%.*g", significant_digits, v); }

std::string FormatFixed(double v, int decimals) {
  if (TooLargeForFixed(v)) return Print("%.*g", 6, v);
  return Print("%.*f", decimals, v);
}

std::string FormatSignedFixed(double v, int decimals) {
  if (TooLargeForFixed(v)) return Print("%+.*g", 6, v);
  return Print("%+.*f", decimals, v);
}

}  // namespace gesture
