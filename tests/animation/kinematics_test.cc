#include "animation/kinematics.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/paths.h"
#include "support/error_id.h"

namespace gesture::animation {
namespace {

using gesture::testing::ErrorWhat;

// Two branches from the root, written out of order, so the tree order (depth first, children by joint name)
// differs from the file's.
const char* kTree = R"(<robot name="tree">
  <link name="base"/><link name="head"/><link name="eye"/><link name="arm"/><link name="hand"/><link name="cam"/>
  <joint name="z_neck" type="revolute"><parent link="base"/><child link="head"/>
    <origin xyz="0 0 0.3" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="eye_slide" type="prismatic"><parent link="head"/><child link="eye"/>
    <origin xyz="0.01 0.02 0.03"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.01" effort="1" velocity="1"/></joint>
  <joint name="camera_mount" type="fixed"><parent link="head"/><child link="cam"/></joint>
  <joint name="a_shoulder" type="continuous"><parent link="base"/><child link="arm"/>
    <origin xyz="0.1 0 0"/></joint>
  <joint name="a_wrist" type="revolute"><parent link="arm"/><child link="hand"/>
    <axis xyz="0.6 0 0.8"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
</robot>)";

std::vector<std::string> Names(const RobotKinematics& k) {
  std::vector<std::string> names;
  for (const auto& j : k.joints) names.push_back(j.name);
  return names;
}

TEST(KinematicsTest, JointsComeInTreeOrderWithTheirParents) {
  const RobotKinematics k = ParseRobotKinematics(kTree, "tree.urdf");
  EXPECT_EQ(k.name, "tree");
  EXPECT_EQ(k.source, "tree.urdf");
  EXPECT_EQ(k.root_link, "base");
  ASSERT_EQ(Names(k), (std::vector<std::string>{"a_shoulder", "a_wrist", "z_neck", "camera_mount", "eye_slide"}));
  std::vector<int> parents;
  for (const auto& j : k.joints) parents.push_back(j.parent_joint);
  EXPECT_EQ(parents, (std::vector<int>{-1, 0, -1, 2, 2}));
  EXPECT_EQ(k.joints[1].parent_link, "arm");
  EXPECT_EQ(k.joints[1].child_link, "hand");
}

TEST(KinematicsTest, KindsOriginsAndAxes) {
  const RobotKinematics k = ParseRobotKinematics(kTree, "tree.urdf");
  EXPECT_EQ(k.joints[0].kind, KinematicJointKind::kContinuous);
  EXPECT_EQ(k.joints[1].kind, KinematicJointKind::kRevolute);
  EXPECT_EQ(k.joints[3].kind, KinematicJointKind::kFixed);
  EXPECT_EQ(k.joints[4].kind, KinematicJointKind::kPrismatic);

  const KinematicJoint& neck = k.joints[2];
  EXPECT_EQ(neck.origin_xyz, (std::array<double, 3>{0, 0, 0.3}));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(neck.origin_rpy[i], 0.1 * (i + 1), 1e-12) << i;
  EXPECT_EQ(neck.axis, (std::array<double, 3>{0, 1, 0}));
  const KinematicJoint& slide = k.joints[4];
  EXPECT_EQ(slide.origin_xyz, (std::array<double, 3>{0.01, 0.02, 0.03}));
  EXPECT_EQ(slide.origin_rpy, (std::array<double, 3>{0, 0, 0}));        // no rpy: no rotation
  EXPECT_EQ(k.joints[1].origin_xyz, (std::array<double, 3>{0, 0, 0}));  // no origin: at the parent's frame
  EXPECT_EQ(k.joints[1].axis, (std::array<double, 3>{0.6, 0, 0.8}));
  EXPECT_EQ(k.joints[0].axis, (std::array<double, 3>{1, 0, 0}));  // URDF's default axis
}

TEST(KinematicsTest, TheShippedRobotIsOneChainThenTwoEyes) {
  const RobotKinematics k = LoadRobotKinematics(DataPath("robots/haru/haru.urdf"));
  EXPECT_EQ(k.name, "haru");
  EXPECT_EQ(k.root_link, "base_link");
  EXPECT_EQ(Names(k),
            (std::vector<std::string>{"base_yaw", "neck_pitch", "neck_roll", "left_eye_yaw", "left_eye_roll",
                                      "left_eye_stroke", "right_eye_yaw", "right_eye_roll", "right_eye_stroke"}));
  for (size_t i = 0; i < k.joints.size(); ++i) {
    const KinematicJoint& j = k.joints[i];
    if (j.parent_joint < 0) {
      EXPECT_EQ(j.parent_link, k.root_link) << j.name;
    } else {
      ASSERT_LT(j.parent_joint, static_cast<int>(i)) << j.name;
      EXPECT_EQ(k.joints[static_cast<size_t>(j.parent_joint)].child_link, j.parent_link) << j.name;
    }
  }
}

TEST(KinematicsTest, ErrorsNameTheFile) {
  EXPECT_EQ(ErrorWhat([] { ParseRobotKinematics("<robot", "bad.urdf"); }),
            "[gesture.robot.urdf] bad.urdf: cannot parse URDF (urdfdom rejected it; see its message above)");
  EXPECT_EQ(ErrorWhat([] { ParseRobotKinematics("<notarobot/>", "bad.urdf"); }),
            "[gesture.robot.urdf] bad.urdf: cannot parse URDF (urdfdom rejected it; see its message above)");
  EXPECT_EQ(ErrorWhat([] {
              ParseRobotKinematics(R"(<robot name="r"><link name="a"/><link name="b"/>
                <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint></robot>)",
                                   "float.urdf");
            }),
            "[gesture.robot.urdf] float.urdf: joint free: joint type not supported by the exporters (revolute, "
            "continuous, prismatic, fixed)");
  EXPECT_EQ(ErrorWhat([] { LoadRobotKinematics("/nonexistent/robot.urdf"); }),
            "[gesture.io.read] /nonexistent/robot.urdf: cannot open file: No such file or directory");
}

}  // namespace
}  // namespace gesture::animation
