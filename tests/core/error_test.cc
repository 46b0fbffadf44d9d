#include "core/error.h"

#include <gtest/gtest.h>

namespace gesture {
namespace {

TEST(ErrorTest, MessageCarriesIdFileLineAndField) {
  Error e("clip.limit", "value 0.9 exceeds 0.6", {.file = "a.json", .line = 12, .field = "tracks[0]"});
  EXPECT_STREQ(e.what(), "[gesture.clip.limit] a.json:12: tracks[0]: value 0.9 exceeds 0.6");
  EXPECT_EQ(e.id(), "clip.limit");
  EXPECT_EQ(e.message(), "value 0.9 exceeds 0.6");
  EXPECT_EQ(e.where().line, 12);
}

TEST(ErrorTest, EmptyLocationPartsAreLeftOut) {
  EXPECT_STREQ(Error("x", "m").what(), "[gesture.x] m");
  EXPECT_STREQ(Error("x", "m", {.field = "f"}).what(), "[gesture.x] f: m");
  EXPECT_STREQ(Error("x", "m", {.line = 3}).what(), "[gesture.x] line 3: m");
  EXPECT_STREQ(Error("x", "m", {.file = "f", .line = 3, .column = 4}).what(), "[gesture.x] f:3:4: m");
}

}  // namespace
}  // namespace gesture
