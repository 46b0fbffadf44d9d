#include "animation/robot_limits.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"

namespace gesture::animation {
namespace {

const std::string kFixture = std::string(GESTURE_TEST_DATA) + "/animation/robot.urdf";

TEST(RobotLimitsTest, ReadsTheJointContract) {
  RobotLimits robot = LoadRobotLimits(kFixture);
  EXPECT_EQ(robot.name, "haru_fixture");
  ASSERT_EQ(robot.joints.size(), 9u);
  EXPECT_EQ(robot.joints.front().name, "base_yaw");  // sorted by name
  const JointLimit* pitch = robot.Find("neck_pitch");
  ASSERT_NE(pitch, nullptr);
  EXPECT_DOUBLE_EQ(pitch->lower, -0.6);
  EXPECT_DOUBLE_EQ(pitch->upper, 0.6);
  EXPECT_DOUBLE_EQ(pitch->velocity, 2.5);
  const JointLimit* stroke = robot.Find("left_eye_stroke");
  ASSERT_NE(stroke, nullptr);
  EXPECT_EQ(stroke->kind, JointKind::kPrismatic);
  EXPECT_STREQ(stroke->Unit(), "m");
  EXPECT_DOUBLE_EQ(stroke->velocity, 0.15);
  EXPECT_EQ(robot.Find("nose"), nullptr);
}

TEST(RobotLimitsTest, ShippedRobotMatchesTheFixture) {
  const std::string shipped = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/haru.urdf";
  if (!std::filesystem::exists(shipped)) GTEST_SKIP() << "robots/haru/haru.urdf not present";
  RobotLimits a = LoadRobotLimits(shipped), b = LoadRobotLimits(kFixture);
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t i = 0; i < a.joints.size(); ++i) {
    EXPECT_EQ(a.joints[i].name, b.joints[i].name);
    EXPECT_EQ(a.joints[i].kind, b.joints[i].kind) << a.joints[i].name;
    EXPECT_DOUBLE_EQ(a.joints[i].lower, b.joints[i].lower) << a.joints[i].name;
    EXPECT_DOUBLE_EQ(a.joints[i].upper, b.joints[i].upper) << a.joints[i].name;
    EXPECT_DOUBLE_EQ(a.joints[i].velocity, b.joints[i].velocity) << a.joints[i].name;
  }
}

TEST(RobotLimitsTest, RejectsMissingLimitsAndBadFiles) {
  const std::string no_limit =
      "<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='prismatic'><parent link='a'/>"
      "<child link='b'/><axis xyz='1 0 0'/><limit lower='0' upper='1' velocity='0' effort='1'/></joint></robot>";
  try {
    ParseRobotLimits(no_limit, "r.urdf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "[gesture.robot.limits] r.urdf: joint 'j': velocity limit must be > 0");
  }
  try {
    ParseRobotLimits("<robot", "bad.urdf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "robot.urdf");
  }
  EXPECT_THROW(LoadRobotLimits("/nonexistent/robot.urdf"), Error);
}

}  // namespace
}  // namespace gesture::animation
