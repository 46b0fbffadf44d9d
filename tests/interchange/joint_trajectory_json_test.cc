#include "interchange/joint_trajectory_json.h"

#include <gtest/gtest.h>

#include <type_traits>

namespace gesture::interchange {
namespace {

TEST(JointTrajectoryJsonTest, HasTheRos2MessageLayout) {
  JointMotion m;
  m.joint_names = {"neck_pitch", "base_yaw"};
  m.fps = 30.0;
  m.time_s = {0.0, 1.0 / 30.0, 1.5};
  m.position = {{0.0, 0.1}, {0.05, 0.1}, {0.2, -0.3}};
  m.velocity = {{0.0, 0.0}, {1.5, 0.0}, {0.0, -2.0}};
  const auto doc = MotionToJointTrajectory(m);
  // compared as the document's own JSON type: clang finds ordered_json == json ambiguous
  EXPECT_EQ(doc["joint_names"], std::decay_t<decltype(doc)>({"neck_pitch", "base_yaw"}));
  EXPECT_EQ(doc["header"]["frame_id"], "");
  ASSERT_EQ(doc["points"].size(), 3u);
  EXPECT_EQ(doc["points"][1]["time_from_start"]["sec"], 0);
  EXPECT_EQ(doc["points"][1]["time_from_start"]["nanosec"], 33333333);
  EXPECT_EQ(doc["points"][2]["time_from_start"]["sec"], 1);
  EXPECT_EQ(doc["points"][2]["time_from_start"]["nanosec"], 500000000);
  EXPECT_DOUBLE_EQ(doc["points"][2]["positions"][1].get<double>(), -0.3);
  EXPECT_DOUBLE_EQ(doc["points"][1]["velocities"][0].get<double>(), 1.5);
  EXPECT_TRUE(doc["points"][0]["accelerations"].empty());
}

TEST(JointTrajectoryJsonTest, ResamplingTakesTheNearestRecordedSample) {
  const std::vector<double> t = {0.0, 0.002, 0.004, 0.034, 0.066, 0.1};
  const std::vector<std::vector<double>> q = {{0}, {1}, {2}, {3}, {4}, {5}};
  const JointMotion m = ResampleAtFps({"j"}, t, q, q, 30.0);
  ASSERT_EQ(m.time_s.size(), 4u);         // 0, 1/30, 2/30, 3/30 (= 0.1)
  EXPECT_DOUBLE_EQ(m.position[1][0], 3);  // 0.0333 -> 0.034
  EXPECT_DOUBLE_EQ(m.position[2][0], 4);  // 0.0667 -> 0.066
  EXPECT_DOUBLE_EQ(m.position[3][0], 5);
}

}  // namespace
}  // namespace gesture::interchange
