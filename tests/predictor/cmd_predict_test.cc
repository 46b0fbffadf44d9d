// Runs the real `gesture predict` executable.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct Result {
  int status;
  std::string output;  // stdout and stderr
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

TEST(CmdPredictTest, BaselineJsonHasEveryWord) {
  const Result r = RunGesture("predict --baseline --text \"The huge ball, don't drop it!\" --emotion happiness --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["model"], "lexical-baseline");
  EXPECT_EQ(j["emotion"], "joy");
  ASSERT_EQ(j["words"].size(), 6u);
  EXPECT_EQ(j["words"][3]["word"], "don't");
  EXPECT_EQ(j["words"][3]["char_begin"], 15);
  EXPECT_TRUE(j["words"][1]["placement"].get<bool>());  // "huge"
}

TEST(CmdPredictTest, TableByDefault) {
  const Result r = RunGesture("predict --model baseline --text \"a tiny bird\" --emotion fear");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("P(gesture)"), std::string::npos);
  EXPECT_NE(r.output.find("tiny"), std::string::npos);
  EXPECT_NE(r.output.find("yes"), std::string::npos);
}

TEST(CmdPredictTest, UnknownEmotionListsTheValidOnes) {
  const Result r = RunGesture("predict --baseline --text hello --emotion boredom");
  EXPECT_EQ(r.status, 2);  // a usage error (docs/errors.md)
  EXPECT_NE(r.output.find("[gesture.cli.bad_value] --emotion: unknown emotion 'boredom'"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("contempt"), std::string::npos) << r.output;
}

TEST(CmdPredictTest, UntrainedTinyModelRunsWhenTheGloveCacheExists) {
  const std::string root = GESTURE_SOURCE_ROOT;
  if (!std::filesystem::exists(root + "/models/cache/glove-6b-100d.bin"))
    GTEST_SKIP() << "models/cache/glove-6b-100d.bin not built (./setup.sh fetches it)";
  const Result r = RunGesture("predict --model " + root +
                              "/models/untrained-tiny --text \"The ball was huge.\" --emotion anger --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_FALSE(j["meaningful"].get<bool>());
  EXPECT_EQ(j["words"].size(), 4u);
}

// Issue 10: predict on a text without words printed an empty table and exited 0 while render refused it.
TEST(CmdPredictTest, TextWithoutWordsIsAnError) {
  for (const char* text : {"\"... !!\"", "\" \""}) {
    const Result r = RunGesture(std::string("predict --baseline --text ") + text);
    EXPECT_EQ(r.status, 1) << text;
    EXPECT_EQ(r.output,
              "error: [gesture.predict.text] --text: text has no words to predict (a word is a run of letters or "
              "digits)\n");
  }
}

}  // namespace
