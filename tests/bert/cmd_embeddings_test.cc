// Runs the real `gesture embeddings encode --bert` on the committed tiny folder.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/file_util.h"
#include "support/gesture_cli.h"

namespace {

const std::string kTiny = std::string(GESTURE_TEST_DATA) + "/bert-tiny";

TEST(CmdEmbeddingsTest, EncodePrintsOneJsonLinePerTextMatchingTheReference) {
  const gesture::ProcessResult r = gesture::testing::Gesture(
      {"embeddings", "encode", "--bert", kTiny, "--tokens", "The ball was huge.", "Don't stop, I can't wait."});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto ref = nlohmann::json::parse(gesture::ReadFile(kTiny + "/reference.json"))["sentences"];
  std::istringstream lines(r.output);
  std::string line;
  for (int index : {0, 2}) {  // the texts are reference sentences 0 and 2
    ASSERT_TRUE(static_cast<bool>(std::getline(lines, line))) << r.output;
    const auto j = nlohmann::json::parse(line);
    const auto& want = ref[static_cast<size_t>(index)];
    EXPECT_EQ(j["text"], want["text"]);
    EXPECT_EQ(j["tokens"], want["tokens"]);
    ASSERT_EQ(j["embedding"].size(), 32u);
    for (size_t k = 0; k < 32; ++k)
      EXPECT_NEAR(j["embedding"][k].get<double>(), want["embedding"][k].get<double>(), 1e-5);
  }
}

TEST(CmdEmbeddingsTest, EncodeErrorsNameTheFolder) {
  const gesture::ProcessResult r =
      gesture::testing::Gesture({"embeddings", "encode", "--bert", "/nonexistent/minilm", "x"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("gesture.bert.folder"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/minilm"), std::string::npos) << r.output;
}

}  // namespace
