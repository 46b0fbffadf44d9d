// Runs the real `gesture embeddings encode --bert` on the committed tiny folder.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/file_util.h"

namespace {

struct Result {
  int status;
  std::string output;
};

Result RunGesture(const std::string& args) {
  const std::string command = std::string(GESTURE_BIN) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), output};
}

const std::string kTiny = std::string(GESTURE_TEST_DATA) + "/bert-tiny";

TEST(CmdEmbeddingsTest, EncodePrintsOneJsonLinePerTextMatchingTheReference) {
  const Result r = RunGesture("embeddings encode --bert " + kTiny + " --tokens \"The ball was huge.\" \"Don't stop, I can't wait.\"");
  ASSERT_EQ(r.status, 0) << r.output;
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
    for (size_t k = 0; k < 32; ++k) EXPECT_NEAR(j["embedding"][k].get<double>(), want["embedding"][k].get<double>(), 1e-5);
  }
}

TEST(CmdEmbeddingsTest, EncodeErrorsNameTheFolder) {
  const Result r = RunGesture("embeddings encode --bert /nonexistent/minilm \"x\"");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("gesture.bert.folder"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/minilm"), std::string::npos) << r.output;
}

}  // namespace
