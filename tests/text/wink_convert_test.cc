#include "text/wink_convert.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "test_util.h"

namespace gesture::text {
namespace {

using testing::TempDir;
using testing::WriteBytes;

std::string ErrorId(const std::string& json) {
  const std::string path = TempDir() + "/bad.json";
  WriteBytes(path, json);
  try {
    ReadWinkEmbeddings(path);
  } catch (const Error& e) {
    return e.id();
  }
  return "(no error)";
}

// The package's shape: header fields, a "words" list, "vectors" with [dim floats, norm, index], "unkVector".
TEST(WinkConvertTest, ReadsFirstDimNumbersOfEachVector) {
  const std::string path = TempDir() + "/wink.json";
  WriteBytes(path, R"({"precision":8,"l2NormIndex":3,"wordIndex":4,"size":3,"dimensions":3,)"
                   R"("words":["the","ball","\"quoted\""],)"
                   R"("vectors":{"the":[0.1,-0.2,3,0.37416574,0],"ball":[1e-2,0,-1.5,1.5,1],)"
                   R"("\"quoted\"":[7,8,9,13.9,2]},"unkVector":[0,0,0,0,-1]})");
  const auto v = ReadWinkEmbeddings(path);
  EXPECT_EQ(v.dim(), 3);
  EXPECT_EQ(v.size(), 3u);
  const float* the = v.Find("the");
  ASSERT_NE(the, nullptr);
  EXPECT_FLOAT_EQ(the[0], 0.1f);
  EXPECT_FLOAT_EQ(the[1], -0.2f);
  EXPECT_FLOAT_EQ(the[2], 3.0f);
  const float* ball = v.Find("ball");
  ASSERT_NE(ball, nullptr);
  EXPECT_FLOAT_EQ(ball[0], 0.01f);
  EXPECT_FLOAT_EQ(ball[2], -1.5f);
  ASSERT_NE(v.Find("\"quoted\""), nullptr);
  EXPECT_EQ(v.Find("unkVector"), nullptr);
}

TEST(WinkConvertTest, MalformedInputsGiveTheirErrors) {
  EXPECT_EQ(ErrorId(R"({"dimensions":3,"vectors":{"the":[0.1,0.2]}})"), "embeddings.shape");
  EXPECT_EQ(ErrorId(R"({"vectors":{"the":[0.1,0.2,0.3]},"dimensions":3})"), "embeddings.shape");
  EXPECT_EQ(ErrorId(R"({"dimensions":2,"vectors":{"the":[0.1,"x",0.3]}})"), "embeddings.parse");
  EXPECT_EQ(ErrorId(R"({"dimensions":2,"vectors":{"the":[0.1,0.2,)"), "embeddings.parse");
  EXPECT_EQ(ErrorId(R"({"dimensions":2})"), "embeddings.parse");
}

}  // namespace
}  // namespace gesture::text
