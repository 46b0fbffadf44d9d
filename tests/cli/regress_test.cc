// gesture regress and check --golden catch a clip edit: a copy of the library where one clip's stroke sync
// point is 200 ms later (every key after t = 0 shifted, so the clip stays valid) makes both fail and name that
// clip. The scheduler compensates the later stroke by starting the clip 200 ms earlier, so the finding is on
// start_ms. Label `regression` (renders two cases twice).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "core/file_util.h"
#include "core/subprocess.h"
#include "support/gesture_cli.h"
#include "support/temp_dir.h"

namespace gesture {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSuite = std::string(GESTURE_SOURCE_ROOT) + "/renders/regression";
const char* kClip = "anger_high_b";
const char* kCase =
    "anger_bins";  // plays anger_low_b, anger_mid and anger_high_b (words 13, 18, 23: variant = word mod 2)

using testing::Gesture;

// Copies animations/ and delays kClip's stroke by shift_s: every sync point and key after 0 moves later.
std::string EditedLibrary(const std::string& dir, double shift_s) {
  const fs::path copy = fs::path(dir) / "animations";
  fs::copy(std::string(GESTURE_SOURCE_ROOT) + "/animations", copy, fs::copy_options::recursive);
  const std::string path = (copy / (std::string(kClip) + ".json")).string();
  json clip = json::parse(ReadFile(path));
  clip["duration_s"] = clip["duration_s"].get<double>() + shift_s;
  for (const char* sync : {"ready", "stroke", "relax", "end"})
    clip["sync"][sync] = clip["sync"][sync].get<double>() + shift_s;
  auto shift = [&](json& keys) {
    for (json& key : keys) {
      if (key["time_s"].get<double>() > 0.0) key["time_s"] = key["time_s"].get<double>() + shift_s;
    }
  };
  for (json& track : clip["tracks"]) shift(track["keys"]);
  if (clip.contains("eyes")) shift(clip["eyes"]);
  WriteFileAtomic(path, clip.dump(2));
  return (copy / "library.json").string();
}

TEST(RegressCommandTest, UneditedCopyPasses) {
  const std::string dir = testing::TempDir("cli_regress");
  const std::string library = EditedLibrary(dir, 0.0);
  const ProcessResult run = Gesture({"regress", "--mapping", library, "--case", kCase, "-o", dir + "/out"});
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("PASS"), std::string::npos) << run.output;
}

TEST(RegressCommandTest, AClipWhoseStrokeIs200msLaterFailsRegressAndCheck) {
  const std::string dir = testing::TempDir("cli_regress");
  const std::string library = EditedLibrary(dir, 0.2);
  const ProcessResult run = Gesture({"regress", "--mapping", library, "--case", kCase, "-o", dir + "/out"});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  // The scheduler starts the clip about 200 ms earlier (its calibrated lag moved with it; the arrival is
  // interpolated between physics steps, so the shift is 200 +- 1 ms).
  const std::string moved = std::string("clip ") + kClip + "): start_ms moved -";
  const size_t at = run.output.find(moved);
  ASSERT_NE(at, std::string::npos) << run.output;
  EXPECT_NEAR(std::stod(run.output.substr(at + moved.size())), 200.0, 1.0) << run.output;
  EXPECT_NE(run.output.find("FAIL " + std::string(kCase)), std::string::npos) << run.output;
  // Only the edited clip moved.
  for (const char* other : {"anger_low_b", "anger_mid"}) {
    EXPECT_EQ(run.output.find(std::string("clip ") + other + "): "), std::string::npos) << other << "\n" << run.output;
  }

  const ProcessResult check =
      Gesture({"check", dir + "/out/" + kCase, "--golden", kSuite + "/" + kCase + "/timing.json"});
  EXPECT_EQ(check.exit_code, 1) << check.output;
  EXPECT_NE(check.output.find("FAIL '"), std::string::npos) << check.output;
  EXPECT_NE(check.output.find(moved), std::string::npos) << check.output;
}

TEST(RegressCommandTest, BadSuiteExitsTwo) {
  const std::string dir = testing::TempDir("cli_regress");
  testing::WriteBytes(dir + "/suite.json", R"({"format": "gesture-regression-suite/1", "cases": [{"id": "x"}]})");
  const ProcessResult run = Gesture({"regress", "--suite", dir, "-o", dir + "/out"});
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(
      run.output.find("[gesture.regress.manifest] " + dir + "/suite.json: cases[0].emotion: required field is missing"),
      std::string::npos)
      << run.output;
  const ProcessResult unknown = Gesture({"regress", "--case", "nope", "-o", dir + "/out"});
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("[gesture.regress.case]"), std::string::npos) << unknown.output;
}

}  // namespace
}  // namespace gesture
