// The band rule and its names, the one definition every module uses.
#include "report/bands.h"

#include <gtest/gtest.h>

namespace gesture::report {
namespace {

TEST(BandsTest, DefaultsAreTheDocumentedBands) {
  const BandLimits limits;
  EXPECT_DOUBLE_EQ(limits.tight_min_ms, -160.0);
  EXPECT_DOUBLE_EQ(limits.tight_max_ms, 0.0);
  EXPECT_DOUBLE_EQ(limits.lenient_abs_ms, 500.0);
  EXPECT_DOUBLE_EQ(kStrokeSearchBeforeMs, 250.0);
  EXPECT_DOUBLE_EQ(kStrokeSearchAfterMs, 300.0);
}

TEST(BandsTest, ClassifyAtTheEdges) {
  EXPECT_EQ(Classify(0.0), Band::kTight);
  EXPECT_EQ(Classify(-160.0), Band::kTight);
  EXPECT_EQ(Classify(0.1), Band::kLenient);
  EXPECT_EQ(Classify(-160.1), Band::kLenient);
  EXPECT_EQ(Classify(500.0), Band::kLenient);
  EXPECT_EQ(Classify(-500.0), Band::kLenient);
  EXPECT_EQ(Classify(500.1), Band::kMiss);
  EXPECT_EQ(Classify(-100.0, {.tight_min_ms = -50.0, .tight_max_ms = 0.0, .lenient_abs_ms = 80.0}), Band::kMiss);
}

TEST(BandsTest, NamesRoundTrip) {
  for (Band b : {Band::kTight, Band::kLenient, Band::kMiss}) EXPECT_EQ(BandFromName(BandName(b)), b);
  EXPECT_FALSE(BandFromName("Tight").has_value());
  EXPECT_FALSE(BandFromName("").has_value());
  for (RequiredBand b : {RequiredBand::kTight, RequiredBand::kLenient}) {
    EXPECT_EQ(RequiredBandFromName(RequiredBandName(b)), b);
  }
  EXPECT_FALSE(RequiredBandFromName("miss").has_value());
}

TEST(BandsTest, ReachesTheRequiredBand) {
  EXPECT_TRUE(Reaches(Band::kTight, RequiredBand::kTight));
  EXPECT_FALSE(Reaches(Band::kLenient, RequiredBand::kTight));
  EXPECT_TRUE(Reaches(Band::kLenient, RequiredBand::kLenient));
  EXPECT_FALSE(Reaches(Band::kMiss, RequiredBand::kLenient));
}

}  // namespace
}  // namespace gesture::report
