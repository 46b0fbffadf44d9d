// gesture check, end to end on timing.json files: the table and summary, exit 1 for a band, video or golden
// failure naming what failed, exit 2 with the documented error id for unreadable or invalid input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "core/subprocess.h"
#include "report/test_timing.h"
#include "support/gesture_cli.h"
#include "support/temp_dir.h"

namespace gesture {
namespace {

using testing::Gesture;

bool Has(const ProcessResult& run, const std::string& part) { return run.output.find(part) != std::string::npos; }

TEST(CheckCommandTest, PrintsEveryGestureAndPassesTheLenientBand) {
  const std::string dir = testing::TempDir("cli_check");
  testing::WriteBytes(dir + "/timing.json", report::fixture::ThreeGestures().dump(2));
  const ProcessResult run = Gesture({"check", dir});
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(Has(run, "   1  huge             joy_high           500.0     420.0     420.0     425.0    -80.0  tight"))
      << run.output;
  EXPECT_TRUE(Has(run, "summary: 3 gestures: 2 tight, 1 lenient, 0 miss")) << run.output;
  EXPECT_TRUE(Has(run, "band lenient (|delta| <= 500 ms): PASS")) << run.output;
  EXPECT_TRUE(Has(run, "result: PASS")) << run.output;
  // A timing.json path works as well as its folder.
  EXPECT_EQ(Gesture({"check", dir + "/timing.json"}).exit_code, 0);
}

TEST(CheckCommandTest, TightBandFailsNamingWordAndClip) {
  const std::string dir = testing::TempDir("cli_check");
  testing::WriteBytes(dir + "/timing.json", report::fixture::ThreeGestures().dump(2));
  const ProcessResult run = Gesture({"check", dir, "--band", "tight"});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_TRUE(Has(run,
                  "FAIL 'wave' (word 2, clip joy_mid): delta -300.0 ms is lenient, outside the tight band "
                  "(-160 <= delta <= 0 ms)"))
      << run.output;
  EXPECT_TRUE(Has(run, "result: FAIL (1 outside the tight band)")) << run.output;
}

// A delivered video that failed its check fails `gesture check` with exit 1, every stroke in the band or not.
TEST(CheckCommandTest, AFailedVideoCheckExitsOne) {
  const std::string dir = testing::TempDir("cli_check");
  auto doc = report::fixture::ThreeGestures();
  doc["video"] = report::fixture::VideoSection(/*pass=*/false);
  doc["summary"]["pass"] = false;
  testing::WriteBytes(dir + "/timing.json", doc.dump(2));
  const ProcessResult run = Gesture({"check", dir});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_TRUE(Has(run, "band lenient (|delta| <= 500 ms): PASS")) << run.output;
  EXPECT_TRUE(Has(run, "FAIL video: audio lag +40.0 ms against speech.wav")) << run.output;
  EXPECT_TRUE(Has(run, "result: FAIL (video check failed)")) << run.output;
  doc["video"] = report::fixture::VideoSection();
  doc["summary"]["pass"] = true;
  testing::WriteBytes(dir + "/timing.json", doc.dump(2));
  EXPECT_EQ(Gesture({"check", dir}).exit_code, 0);
}

TEST(CheckCommandTest, GoldenFindingsAndTolerance) {
  const std::string dir = testing::TempDir("cli_check");
  auto golden = report::fixture::ThreeGestures();
  testing::WriteBytes(dir + "/golden.json", golden.dump(2));
  auto actual = golden;
  actual["gestures"][2]["sim_stroke_ms"] = 1960.0;  // +40 ms
  actual["gestures"][2]["delta_ms"] = -40.0;
  actual["gestures"][2]["frame_stroke_ms"] = nullptr;  // so that the witnesses cannot disagree
  actual["gestures"][2]["frame_delta_ms"] = nullptr;
  testing::WriteBytes(dir + "/timing.json", actual.dump(2));
  ProcessResult run = Gesture({"check", dir, "--golden", dir + "/golden.json"});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_TRUE(Has(run,
                  "FAIL 'boat' (word 6, clip joy_low): sim_stroke_ms moved +40.0 ms (1920.0 -> 1960.0; "
                  "tolerance 33.3 ms)"))
      << run.output;
  EXPECT_TRUE(Has(run, "golden " + dir + "/golden.json: 3 matched, 1 findings (tolerance 33.3 ms): FAIL"))
      << run.output;
  run = Gesture({"check", dir, "--golden", dir + "/golden.json", "--tolerance-ms", "50"});
  EXPECT_EQ(run.exit_code, 0) << run.output;
  // The golden itself matches.
  EXPECT_EQ(Gesture({"check", dir + "/golden.json", "--golden", dir + "/golden.json", "--tolerance-ms", "0"}).exit_code,
            0);
}

TEST(CheckCommandTest, UnreadableOrInvalidInputExitsTwo) {
  const std::string dir = testing::TempDir("cli_check");
  ProcessResult run = Gesture({"check", dir});  // a folder without timing.json
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_TRUE(Has(run, "error: [gesture.report.read] " + dir + "/timing.json: cannot read the timing report"))
      << run.output;

  auto doc = report::fixture::ThreeGestures();
  doc["gestures"][1].erase("sim_stroke_ms");
  testing::WriteBytes(dir + "/timing.json", doc.dump(2));
  run = Gesture({"check", dir});
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_TRUE(Has(run, "error: [gesture.report.input] " + dir +
                           "/timing.json: gestures[1].sim_stroke_ms: required field is missing"))
      << run.output;

  testing::WriteBytes(dir + "/timing.json", report::fixture::ThreeGestures().dump(2));
  run = Gesture({"check", dir, "--golden", dir + "/nope.json"});
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_TRUE(Has(run, "[gesture.report.read] " + dir + "/nope.json")) << run.output;
  EXPECT_NE(Gesture({"check", dir, "--band", "loose"}).exit_code, 0);
}

}  // namespace
}  // namespace gesture
