#include "core/paths.h"

#include <gtest/gtest.h>

namespace gesture {
namespace {

TEST(PathsTest, RobotUrdfFollowsTheFolderLayout) {
  EXPECT_EQ(RobotUrdfPath("robots/haru"), "robots/haru/haru.urdf");
  EXPECT_EQ(RobotUrdfPath("robots/haru/"), "robots/haru/haru.urdf");
  EXPECT_EQ(RobotUrdfPath("/abs/robots/mini"), "/abs/robots/mini/mini.urdf");
}

// Render folders name their inputs relative to the data root, so the same render is the same file everywhere.
TEST(PathsTest, DataRelativePathInsideAndOutsideTheRoot) {
  const std::string root = DataRoot();
  EXPECT_EQ(DataRelativePath(root + "/animations/library.json"), "animations/library.json");
  EXPECT_EQ(DataRelativePath(root + "/models/./paper-arousal"), "models/paper-arousal");
  EXPECT_EQ(DataRelativePath(root + "/models/../animations/x.json"), "animations/x.json");
  EXPECT_EQ(DataRelativePath("/elsewhere/mine/library.json"), "/elsewhere/mine/library.json");
  EXPECT_EQ(DataRelativePath(root + "/../sibling/library.json"), root + "/../sibling/library.json");
  EXPECT_EQ(DataRelativePath(""), "");
}

}  // namespace
}  // namespace gesture
