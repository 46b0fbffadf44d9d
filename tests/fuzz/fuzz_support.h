// Shared by the libFuzzer targets in this folder (docs/reliability.md). Each target feeds the bytes to one parser
// the way its file loader would, then uses the result a little the way the program does. A gesture::Error is the
// parser rejecting the input cleanly, so it is caught; anything else escaping (a std exception from a library, a
// sanitizer report, a timeout, running out of memory) is a finding that libFuzzer reports as a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"

namespace gesture::fuzz {

inline std::string Bytes(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs fn, swallowing only the project's own clean rejections.
template <typename Fn>
void RejectsCleanly(Fn&& fn) {
  try {
    fn();
  } catch (const gesture::Error&) {
  }
}

}  // namespace gesture::fuzz
