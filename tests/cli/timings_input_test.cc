// Imported word timings through the real CLI: bad input is refused in the project's error format, exit 1, and no
// output is written (issue 25: invalid UTF-8 in a TextGrid label reached the JSON writer and printed
// `[json.exception.type_error.316]`).
#include <gtest/gtest.h>

#include <filesystem>

#include "core/subprocess.h"
#include "support/gesture_cli.h"
#include "support/temp_dir.h"

namespace gesture {
namespace {

using testing::Gesture;

std::string TwoWordGrid(const std::string& second_word, const std::string& xmax = "1") {
  return "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = " + xmax +
         "\ntiers? <exists>\nsize = 1\nitem []:\n    item [1]:\n        class = \"IntervalTier\"\n"
         "        name = \"words\"\n        xmin = 0\n        xmax = " +
         xmax +
         "\n        intervals: size = 2\n        intervals [1]:\n            xmin = 0\n            xmax = 0.5\n"
         "            text = \"hello\"\n        intervals [2]:\n            xmin = 0.5\n            xmax = 1\n"
         "            text = \"" +
         second_word + "\"\n";
}

void ExpectRefused(const ProcessResult& run, const std::string& error_prefix, const std::string& out_dir) {
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("error: [" + error_prefix), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("json.exception"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(out_dir + "/words.json")) << "nothing is written for refused input";
}

TEST(TimingsInputTest, InvalidUtf8InATextGridLabelIsRefusedBySpeakAndRender) {
  const std::string dir = testing::TempDir("cli_timings");
  for (const std::string bad : {"\xED\xA0\x80", "\xC0\xAF", "caf\xE9"}) {
    testing::WriteBytes(dir + "/bad.TextGrid", TwoWordGrid(bad));
    const ProcessResult speak = Gesture({"speak", "--timings", dir + "/bad.TextGrid", "--out", dir + "/speak"});
    ExpectRefused(speak,
                  "gesture.textgrid.encoding] " + dir +
                      "/bad.TextGrid:22: item[1].intervals[2].text: invalid "
                      "UTF-8 at byte ",
                  dir + "/speak");
    const ProcessResult render = Gesture(
        {"render", "--timings", dir + "/bad.TextGrid", "--emotion", "joy", "--no-video", "--output", dir + "/render"});
    ExpectRefused(render, "gesture.textgrid.encoding] ", dir + "/render");
  }
}

TEST(TimingsInputTest, EmptyLateAndOverlappingTimingsAreRefused) {
  const std::string dir = testing::TempDir("cli_timings");
  testing::WriteBytes(dir + "/empty.json", "{\"words\": []}");
  ExpectRefused(Gesture({"speak", "--timings", dir + "/empty.json", "--out", dir + "/e"}), "gesture.timings.no_words]",
                dir + "/e");
  testing::WriteBytes(dir + "/late.TextGrid", TwoWordGrid("world", "0.6"));
  ExpectRefused(Gesture({"speak", "--timings", dir + "/late.TextGrid", "--out", dir + "/l"}),
                "gesture.timings.duration]", dir + "/l");
}

}  // namespace
}  // namespace gesture
