#include "core/paths.h"

#include <gtest/gtest.h>

namespace gesture {
namespace {

TEST(PathsTest, RobotUrdfFollowsTheFolderLayout) {
  EXPECT_EQ(RobotUrdfPath("robots/haru"), "robots/haru/haru.urdf");
  EXPECT_EQ(RobotUrdfPath("robots/haru/"), "robots/haru/haru.urdf");
  EXPECT_EQ(RobotUrdfPath("/abs/robots/mini"), "/abs/robots/mini/mini.urdf");
}

}  // namespace
}  // namespace gesture
