// SplitMix64 reproduces the reference sequence, so seeded weights and projections are the same everywhere.
#include "core/random.h"

#include <gtest/gtest.h>

namespace gesture {
namespace {

TEST(RandomTest, SplitMix64FromSeedZeroIsTheReferenceSequence) {
  uint64_t state = 0;
  EXPECT_EQ(SplitMix64(state), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(SplitMix64(state), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(SplitMix64(state), 0x06C45D188009454FULL);
  EXPECT_EQ(state, 3 * 0x9E3779B97F4A7C15ULL);
}

}  // namespace
}  // namespace gesture
