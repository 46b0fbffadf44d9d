// Wall-clock bounds of tests that wait for real work (a render, a child process): multiplied by
// GESTURE_TEST_TIME_SCALE, which a sanitizer build sets for every test (tests/CMakeLists.txt; ASan + UBSan run the
// code several times slower, docs/reliability.md). Unset in the normal build, where the bounds stay as written.
#pragma once

#include <chrono>
#include <cstdlib>
#include <string>

namespace gesture::testing {

// The factor: GESTURE_TEST_TIME_SCALE when it is a number >= 1, else 1.
inline double TimeScale() {
  const char* text = std::getenv("GESTURE_TEST_TIME_SCALE");
  if (text == nullptr) return 1.0;
  char* end = nullptr;
  const double factor = std::strtod(text, &end);
  return end != text && *end == '\0' && factor >= 1.0 ? factor : 1.0;
}

// `bound` times the factor, in the same unit.
template <class Rep, class Period>
std::chrono::duration<Rep, Period> Scaled(std::chrono::duration<Rep, Period> bound) {
  return std::chrono::duration<Rep, Period>(static_cast<Rep>(bound.count() * TimeScale()));
}

}  // namespace gesture::testing
