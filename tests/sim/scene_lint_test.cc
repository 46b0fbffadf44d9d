// gesture lint's scene check (src/sim/scene_lint.h): the shipped robot agrees with its URDF; an MJCF range that
// differs from the URDF's, and a scene that does not load, are issues of that scene.
#include "sim/scene_lint.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/file_util.h"
#include "support/temp_dir.h"

namespace gesture::sim {
namespace {

namespace fs = std::filesystem;

const std::string kRobots = std::string(GESTURE_SOURCE_ROOT) + "/robots";

// robots/haru copied into a fresh robots folder.
std::string CopyOfRobots() {
  const std::string dir = testing::TempDir("scene_lint") + "/robots";
  fs::create_directories(dir);
  fs::copy(kRobots + "/haru", dir + "/haru", fs::copy_options::recursive);
  return dir;
}

TEST(SceneLintTest, ShippedSceneAgreesWithItsUrdf) {
  const animation::LintResult result = LintScenes({.robots_dir = kRobots});
  ASSERT_EQ(result.sections.size(), 1u);
  EXPECT_EQ(result.sections[0].what, "scene " + kRobots + "/haru/scene.xml");
  EXPECT_NE(result.sections[0].summary.find("joints, 0.5 s at home without warnings"), std::string::npos)
      << result.sections[0].summary;
  EXPECT_EQ(result.IssueCount(), 0u);
}

TEST(SceneLintTest, ARangeThatDiffersFromTheUrdfIsAnIssue) {
  const std::string robots = CopyOfRobots();
  const std::string mjcf = robots + "/haru/haru.xml";
  std::string xml = ReadFile(mjcf);
  const std::string from = R"(axis="0 1 0" range="-0.6 0.6")";
  ASSERT_NE(xml.find(from), std::string::npos) << "fixture assumption: neck_pitch's default class";
  xml.replace(xml.find(from), from.size(), R"(axis="0 1 0" range="-0.5 0.6")");
  WriteFileAtomic(mjcf, xml);
  const animation::LintResult result = LintScenes({.robots_dir = robots});
  ASSERT_EQ(result.IssueCount(), 1u);
  const Error& issue = result.sections[0].issues[0];
  EXPECT_EQ(issue.id(), "lint.mjcf_range");
  EXPECT_EQ(issue.where().file, robots + "/haru/scene.xml");
  EXPECT_EQ(issue.where().field, "joint neck_pitch");
  EXPECT_EQ(issue.message(), "MJCF range [-0.500000, 0.600000] differs from the URDF's [-0.600000, 0.600000]");
  // a tolerance wider than the difference accepts it
  EXPECT_EQ(LintScenes({.robots_dir = robots, .range_tolerance = 0.2}).IssueCount(), 0u);
}

TEST(SceneLintTest, ASceneThatDoesNotLoadIsItsIssue) {
  const std::string robots = CopyOfRobots();
  WriteFileAtomic(robots + "/haru/scene.xml", "<mujoco><include file=\"missing.xml\"/></mujoco>");
  const animation::LintResult result = LintScenes({.robots_dir = robots});
  ASSERT_EQ(result.sections.size(), 1u);
  EXPECT_EQ(result.IssueCount(), 1u);
  EXPECT_TRUE(result.sections[0].summary.empty());
}

TEST(SceneLintTest, AFolderWithoutScenesHasNoSection) {
  EXPECT_TRUE(LintScenes({.robots_dir = testing::TempDir("scene_lint")}).sections.empty());
}

}  // namespace
}  // namespace gesture::sim
