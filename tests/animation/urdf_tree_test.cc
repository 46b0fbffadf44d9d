#include "animation/urdf_tree.h"

#include <gtest/gtest.h>

#include "animation/kinematics.h"
#include "animation/robot_limits.h"
#include "core/error.h"

namespace gesture::animation {
namespace {

// Links a and b hang off each other through two joints, not off the root (found by tests/fuzz urdf: a joint's
// parent changed to one of its descendants). urdfdom accepts it.
const char* kLoop = R"(<?xml version="1.0"?>
<robot name="loop">
  <link name="base"/><link name="a"/><link name="b"/>
  <joint name="j_ab" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j_ba" type="revolute"><parent link="b"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";

TEST(UrdfTreeTest, RefusesJointsThatCloseALoop) {
  for (auto parse : {+[](const std::string& xml) { (void)ParseRobotLimits(xml, "loop.urdf"); },
                     +[](const std::string& xml) { (void)ParseRobotKinematics(xml, "loop.urdf"); }}) {
    try {
      parse(kLoop);
      FAIL() << "accepted a URDF whose joints form a loop";
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "robot.urdf");
      EXPECT_EQ(e.where().file, "loop.urdf");
      EXPECT_EQ(e.message(),
                "link 'a' is not reachable from the root link 'base' (joint 'j_ba' closes a loop); a URDF must be "
                "one tree");
    }
  }
}

TEST(UrdfTreeTest, AcceptsATree) {
  const char* tree = R"(<robot name="tree"><link name="base"/><link name="a"/>
    <joint name="j" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint></robot>)";
  const auto model = ParseUrdfTree(tree, "tree.urdf");
  EXPECT_EQ(model->getRoot()->name, "base");
  EXPECT_EQ(model->links_.size(), 2u);
}

}  // namespace
}  // namespace gesture::animation
