// gesture lint's GL-free checks (src/animation/lint.h) on the shipped robot and library, and on folders with a
// loose clip, no index and no folder at all.
#include "animation/lint.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "support/error_id.h"
#include "support/temp_dir.h"

namespace gesture::animation {
namespace {

namespace fs = std::filesystem;

const std::string kRobots = std::string(GESTURE_SOURCE_ROOT) + "/robots";
const std::string kAnimations = std::string(GESTURE_SOURCE_ROOT) + "/animations";

LintParams Shipped() { return {.robots_dir = kRobots, .animations_dir = kAnimations}; }

// A copy of the shipped animations folder, so a test may add or remove files.
std::string CopyOfAnimations() {
  const std::string dir = testing::TempDir("lint");
  for (const auto& entry : fs::directory_iterator(kAnimations))
    if (entry.path().extension() == ".json") fs::copy_file(entry.path(), fs::path(dir) / entry.path().filename());
  return dir;
}

TEST(LintTest, ShippedRobotHasLimitsOnEveryMovableJoint) {
  const LintResult result = LintRobots(Shipped());
  ASSERT_EQ(result.sections.size(), 1u);
  EXPECT_EQ(result.sections[0].what, "robot " + kRobots + "/haru/haru.urdf");
  EXPECT_NE(result.sections[0].summary.find(" movable joints"), std::string::npos) << result.sections[0].summary;
  EXPECT_EQ(result.IssueCount(), 0u);
}

TEST(LintTest, ShippedLibraryUsesEveryClipAndHasNoIssue) {
  const LintResult result = LintAnimations(Shipped());
  ASSERT_EQ(result.sections.size(), 1u) << "one index, no clip outside it";
  EXPECT_EQ(result.sections[0].what, "library " + kAnimations + "/library.json");
  EXPECT_EQ(result.sections[0].summary, "49 clips, 24 (emotion, bin) entries, 48 variants");
  EXPECT_EQ(result.IssueCount(), 0u);
}

// A clip no index names is linted on its own; a file that is no clip is its issue.
TEST(LintTest, ClipsOutsideEveryIndexAreCheckedToo) {
  const std::string dir = CopyOfAnimations();
  fs::copy_file(fs::path(dir) / "joy_high.json", fs::path(dir) / "spare.json");
  testing::WriteBytes(dir + "/broken.json", "{");
  LintParams params = Shipped();
  params.animations_dir = dir;
  const LintResult result = LintAnimations(params);
  ASSERT_EQ(result.sections.size(), 2u);
  EXPECT_EQ(result.sections[1].what, "clips not in any index");
  EXPECT_EQ(result.sections[1].summary, "2 clips");
  ASSERT_EQ(result.IssueCount(), 1u);
  EXPECT_EQ(result.sections[1].issues[0].where().file, dir + "/broken.json");
}

TEST(LintTest, MappingChecksOnlyThatIndex) {
  const std::string dir = CopyOfAnimations();
  fs::copy_file(fs::path(dir) / "joy_high.json", fs::path(dir) / "spare.json");
  LintParams params = Shipped();
  params.animations_dir = dir;
  params.mapping = dir + "/library.json";
  EXPECT_EQ(LintAnimations(params).sections.size(), 1u) << "the loose clip is not looked at";
}

// A remapped clip is a warning of the library's section: lint passes.
TEST(LintTest, ARemappedClipIsAWarningNotAnIssue) {
  const std::string dir = CopyOfAnimations();
  nlohmann::json index = nlohmann::json::parse(ReadFile(dir + "/library.json"));
  index["clips"]["joy"]["mid"] = {"joy_high.json", "joy_mid_b.json"};
  WriteFileAtomic(dir + "/library.json", index.dump(2));
  LintParams params = Shipped();
  params.mapping = dir + "/library.json";
  const LintResult result = LintAnimations(params);
  ASSERT_EQ(result.sections.size(), 1u);
  EXPECT_EQ(result.IssueCount(), 0u) << result.sections[0].issues.front().what();
  EXPECT_EQ(result.WarningCount(), 1u);
  ASSERT_EQ(result.sections[0].warnings.size(), 1u);
  const Error& w = result.sections[0].warnings[0];
  EXPECT_EQ(w.id(), "library.remapped");
  EXPECT_EQ(w.where().file, dir + "/library.json");
  EXPECT_EQ(w.where().field, "clips.joy.mid[0]");
  EXPECT_EQ(w.message(), "clip 'joy_high' (authored for joy/high) is listed under joy/mid");
  EXPECT_TRUE(result.sections[0].notes.empty());
  EXPECT_EQ(LintAnimations(Shipped()).WarningCount(), 0u) << "the shipped library plays every clip as authored";
}

TEST(LintTest, AFolderWithoutIndexIsAnIssue) {
  const std::string dir = testing::TempDir("lint");
  LintParams params = Shipped();
  params.animations_dir = dir;
  const LintResult result = LintAnimations(params);
  ASSERT_EQ(result.IssueCount(), 1u);
  EXPECT_EQ(
      std::string(result.sections[0].issues[0].what()),
      "[gesture.lint.no_library] " + dir + ": no library index (\"format\": \"gesture-library/1\") in this folder");
}

TEST(LintTest, AMissingFolderNamesItsField) {
  LintParams params = Shipped();
  params.animations_dir = testing::TempDir("lint") + "/missing";
  EXPECT_EQ(testing::ErrorWhat([&] { LintAnimations(params); }),
            "[gesture.lint.usage] " + params.animations_dir + ": animations_dir: not a folder");
}

TEST(LintTest, AnUnreadableRobotStopsTheAnimationCheck) {
  LintParams params = Shipped();
  params.urdf = testing::TempDir("lint") + "/none.urdf";
  const LintResult result = LintAnimations(params);
  ASSERT_EQ(result.sections.size(), 1u);
  EXPECT_EQ(result.sections[0].summary, "robot unreadable");
  EXPECT_EQ(result.IssueCount(), 1u);
}

}  // namespace
}  // namespace gesture::animation
