// SplitMix64, the project's one seeded generator: the same seed gives the same numbers on every machine and
// build, so random weights and test embeddings are reproducible bit for bit.
#pragma once

#include <cstdint>

namespace gesture {

// Advances `state` and returns the next 64-bit value (Steele, Lea and Flood's SplitMix64).
inline uint64_t SplitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace gesture
