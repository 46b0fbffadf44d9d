#include "interchange/bvh.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/paths.h"

namespace gesture::interchange {
namespace {

// A small chain with a rotated fixed mount, a prismatic joint and a joint about a tilted axis, so the
// conversion has rest rotations and folded fixed joints to get right.
const char* kUrdf = R"(<robot name="toy">
  <link name="base"/><link name="mount"/><link name="arm"/><link name="slider"/><link name="tip"/>
  <joint name="mount_fixed" type="fixed"><parent link="base"/><child link="mount"/>
    <origin xyz="0 0 0.1" rpy="0.3 0 0.5"/></joint>
  <joint name="shoulder" type="revolute"><parent link="mount"/><child link="arm"/>
    <origin xyz="0.02 0 0.05" rpy="0 0.2 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="extend" type="prismatic"><parent link="arm"/><child link="slider"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.05" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="continuous"><parent link="slider"/><child link="tip"/>
    <origin xyz="0 0.01 0" rpy="0 0 0"/><axis xyz="0.6 0 0.8"/></joint>
</robot>)";

JointMotion ToyMotion() {
  JointMotion m;
  m.joint_names = {"shoulder", "extend", "wrist"};
  m.fps = 10.0;
  for (int f = 0; f < 12; ++f) {
    const double t = f / 10.0;
    m.time_s.push_back(t);
    m.position.push_back({1.2 * std::sin(3 * t), 0.04 * t, -2.5 + 5.0 * t / 1.1});
    m.velocity.push_back({0, 0, 0});
  }
  return m;
}

TEST(BvhTest, RoundTripRecoversEveryJointAngle) {
  const auto kinematics = animation::ParseRobotKinematics(kUrdf, "toy.urdf");
  const JointMotion motion = ToyMotion();
  const std::string text = MotionToBvh(kinematics, motion);
  const BvhDocument bvh = ParseBvh(text, "toy.bvh");
  EXPECT_EQ(bvh.frames.size(), 12u);
  EXPECT_NEAR(bvh.frame_time_s, 0.1, 1e-9);
  EXPECT_EQ(bvh.channel_count, 6 + 3 + 6 + 3);
  EXPECT_EQ(bvh.nodes[bvh.NodeIndex("extend")].parent, bvh.NodeIndex("shoulder"));
  EXPECT_EQ(bvh.NodeIndex("mount_fixed"), -1) << "fixed joints are folded, not exported";
  const JointMotion back = JointMotionFromBvh(kinematics, bvh);
  ASSERT_EQ(back.joint_names, motion.joint_names);
  for (size_t f = 0; f < motion.time_s.size(); ++f) {
    for (size_t j = 0; j < 3; ++j) {
      EXPECT_NEAR(back.position[f][j], motion.position[f][j], 1e-5) << motion.joint_names[j] << " frame " << f;
    }
  }
}

TEST(BvhTest, OffsetsAreInCentimetresAndIncludeFoldedFixedJoints) {
  const auto kinematics = animation::ParseRobotKinematics(kUrdf, "toy.urdf");
  const BvhDocument bvh = ParseBvh(MotionToBvh(kinematics, ToyMotion()), "toy.bvh");
  const auto& shoulder = bvh.nodes[bvh.NodeIndex("shoulder")];
  // base -> mount: (0, 0, 0.1), rotated by rpy (0.3, 0, 0.5) = Rz(0.5) Rx(0.3); then (0.02, 0, 0.05) in the mount
  // frame. Worked by hand: Rx(0.3) (0.02, 0, 0.05) = (0.02, -0.05 sin 0.3, 0.05 cos 0.3), then Rz(0.5).
  const double y1 = -0.05 * std::sin(0.3), z1 = 0.05 * std::cos(0.3);
  const double x = 0.02 * std::cos(0.5) - y1 * std::sin(0.5), y = 0.02 * std::sin(0.5) + y1 * std::cos(0.5);
  EXPECT_NEAR(shoulder.offset[0], 100.0 * x, 1e-5);
  EXPECT_NEAR(shoulder.offset[1], 100.0 * y, 1e-5);
  EXPECT_NEAR(shoulder.offset[2], 100.0 * (0.1 + z1), 1e-5);
  EXPECT_NEAR(bvh.nodes[bvh.NodeIndex("extend")].offset[2], 10.0, 1e-6) << "0.1 m = 10 cm";
}

TEST(BvhTest, TheShippedRobotExportsEveryMovableJoint) {
  const auto kinematics = animation::LoadRobotKinematics(DataPath("robots/haru/haru.urdf"));
  JointMotion motion;
  motion.fps = 30;
  motion.joint_names = {"neck_pitch", "left_eye_stroke"};
  motion.time_s = {0.0};
  motion.position = {{0.3, 0.01}};
  motion.velocity = {{0, 0}};
  const BvhDocument bvh = ParseBvh(MotionToBvh(kinematics, motion), "haru.bvh");
  for (const char* joint : {"base_yaw", "neck_pitch", "neck_roll", "left_eye_yaw", "left_eye_roll", "left_eye_stroke",
                            "right_eye_yaw", "right_eye_roll", "right_eye_stroke"}) {
    EXPECT_GE(bvh.NodeIndex(joint), 0) << joint;
  }
  const JointMotion back = JointMotionFromBvh(kinematics, bvh);
  EXPECT_NEAR(back.position[0][static_cast<size_t>(back.JointIndex("neck_pitch"))], 0.3, 1e-6);
  EXPECT_NEAR(back.position[0][static_cast<size_t>(back.JointIndex("left_eye_stroke"))], 0.01, 1e-6);
  EXPECT_NEAR(back.position[0][static_cast<size_t>(back.JointIndex("base_yaw"))], 0.0, 1e-9);
}

TEST(BvhTest, AJointTheRobotLacksIsAnError) {
  const auto kinematics = animation::ParseRobotKinematics(kUrdf, "toy.urdf");
  JointMotion motion = ToyMotion();
  motion.joint_names[0] = "elbow";
  try {
    MotionToBvh(kinematics, motion);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "export.bvh");
    EXPECT_NE(std::string(e.what()).find("elbow"), std::string::npos);
  }
}

TEST(BvhTest, ParserNamesTheLineOfAProblemAndCountsValuesFromTheFile) {
  const auto kinematics = animation::ParseRobotKinematics(kUrdf, "toy.urdf");
  std::string text = MotionToBvh(kinematics, ToyMotion());
  // A claimed frame count larger than the data is rejected, not allocated.
  const size_t at = text.find("Frames: 12");
  ASSERT_NE(at, std::string::npos);
  std::string lying = text;
  lying.replace(at, 10, "Frames: 999999999");
  try {
    ParseBvh(lying, "lying.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "bvh.parse");
    EXPECT_NE(std::string(e.what()).find("lying.bvh"), std::string::npos);
  }
  std::string broken = text;
  broken.replace(broken.find("OFFSET"), 6, "OFFSTE");
  try {
    ParseBvh(broken, "broken.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.bvh:4"), std::string::npos) << e.what();
  }
}

// Found by the fuzz target (2026-12-24): a frame count beyond what a size_t holds was converted before it was
// compared (UBSan: 8.97778e+38 is outside the range of unsigned long); and a hierarchy without channels matched any
// count of empty frames (a billion of them would be allocated). Both are refused naming the count.
TEST(BvhTest, AFrameCountTheValuesCannotHoldIsRefusedBeforeItIsUsed) {
  const auto kinematics = animation::ParseRobotKinematics(kUrdf, "toy.urdf");
  const std::string text = MotionToBvh(kinematics, ToyMotion());
  const size_t at = text.find("Frames: 12");
  ASSERT_NE(at, std::string::npos);
  std::string huge = text;
  huge.replace(at, 10, "Frames: 897777777777777777777777777777777777713");
  try {
    ParseBvh(huge, "huge.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "bvh.parse");
    EXPECT_NE(std::string(e.what()).find("Frames: 8.97778e+38 frames, but MOTION holds "), std::string::npos)
        << e.what();
  }
  const std::string no_channels =
      "HIERARCHY\nROOT base\n{\n  OFFSET 0 0 0\n  CHANNELS 0\n}\nMOTION\nFrames: 1000000000\nFrame Time: 0.04\n";
  try {
    ParseBvh(no_channels, "empty.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Frames: 1e+09 frames, but MOTION holds 0 values for 0 channels"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gesture::interchange
