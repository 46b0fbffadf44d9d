#include "sim/sim.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "sim/mujoco_error.h"

namespace gesture::sim {
namespace {

const std::string kFixture = std::string(GESTURE_TEST_DATA) + "/sim/two_joint.xml";

TEST(SimModelTest, ListsHingeAndSlideJointsWithActuators) {
  const SimModel model = SimModel::Load(kFixture);
  ASSERT_EQ(model.joints().size(), 2u);
  EXPECT_EQ(model.joints()[0].name, "hinge");
  EXPECT_EQ(model.joints()[0].type, JointType::kRevolute);
  EXPECT_EQ(model.joints()[1].type, JointType::kPrismatic);
  EXPECT_EQ(model.joints()[1].actuator_id, 1);
  EXPECT_DOUBLE_EQ(model.joints()[1].upper, 0.02);
  EXPECT_DOUBLE_EQ(model.joints()[0].axis[2], 1.0);
  EXPECT_EQ(model.GeomId("arm_geom"), 1);
  EXPECT_EQ(model.GeomId("missing"), -1);
}

TEST(SimModelTest, LoadErrorNamesTheFile) {
  try {
    SimModel::Load("/nonexistent/robot.xml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "sim.load");
    EXPECT_EQ(e.where().file, "/nonexistent/robot.xml");
  }
}

TEST(SimModelTest, UnknownJointListsValidNames) {
  const SimModel model = SimModel::Load(kFixture);
  try {
    model.JointIndex("elbow");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "sim.unknown_joint");
    EXPECT_EQ(e.message(), "unknown joint 'elbow'; the model has: hinge, slide");
  }
}

TEST(SimStateTest, KeyframeResetSetsPoseAndHoldingTargets) {
  const SimModel model = SimModel::Load(kFixture);
  SimState state(model);
  state.ResetToKeyframe("bent");
  EXPECT_DOUBLE_EQ(state.JointPosition("hinge"), 0.5);
  EXPECT_DOUBLE_EQ(state.data()->ctrl[0], 0.5);
  state.StepFor(0.5);
  EXPECT_NEAR(state.JointPosition("hinge"), 0.5, 1e-3);  // targets hold the keyframe pose
  EXPECT_THROW(state.ResetToKeyframe("missing"), Error);
}

TEST(SimStateTest, TargetsAreClampedAndTracked) {
  const SimModel model = SimModel::Load(kFixture);
  SimState state(model);
  state.ResetToKeyframe("home");
  state.SetTarget("slide", 0.5);  // beyond the range
  EXPECT_DOUBLE_EQ(state.data()->ctrl[1], 0.02);
  state.StepFor(1.0);
  EXPECT_NEAR(state.time(), 1.0, 1e-9);
  EXPECT_NEAR(state.JointPosition("slide"), 0.02, 1e-3);
  EXPECT_TRUE(state.Warnings().empty());
}

TEST(SimStateTest, BadStateBecomesAWarningError) {
  const SimModel model = SimModel::Load(kFixture);
  SimState state(model);
  state.data()->qvel[0] = std::numeric_limits<double>::quiet_NaN();
  state.Step();
  ASSERT_FALSE(state.Warnings().empty());
  try {
    state.ThrowIfWarnings();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "sim.warning");
    EXPECT_NE(e.message().find("bad qvel"), std::string::npos) << e.what();
  }
}

TEST(MujocoHandlersTest, ErrorsThrowInsteadOfExiting) {
  InstallMujocoHandlers();
  try {
    mju_error("deliberate test error");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "sim.mujoco_error");
    EXPECT_EQ(e.message(), "MuJoCo error: deliberate test error");
  }
}

TEST(TrajectoryTest, RecordsEveryJointAndWritesCsv) {
  const SimModel model = SimModel::Load(kFixture);
  SimState state(model);
  Trajectory trajectory;
  state.SetTarget("hinge", 0.3);
  for (int i = 0; i < 3; ++i) {
    trajectory.Record(state);
    state.Step();
  }
  ASSERT_EQ(trajectory.time_s.size(), 3u);
  EXPECT_EQ(trajectory.JointColumn("slide"), 1);
  EXPECT_EQ(trajectory.JointColumn("nope"), -1);
  const std::string csv = trajectory.ToCsv();
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "time_s,hinge_pos,slide_pos,hinge_vel,slide_vel");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}

}  // namespace
}  // namespace gesture::sim

namespace gesture::sim {
namespace {

TEST(SimStateTest, SetJointPositionPosesKinematicallyAndClamps) {
  const SimModel model = SimModel::Load(std::string(GESTURE_TEST_DATA) + "/sim/two_joint.xml");
  SimState state(model);
  state.SetJointPosition("hinge", 0.4);
  state.SetJointPosition("slide", 1.0);
  EXPECT_DOUBLE_EQ(state.JointPosition("hinge"), 0.4);
  EXPECT_DOUBLE_EQ(state.JointPosition("slide"), 0.02);
  EXPECT_DOUBLE_EQ(state.data()->ctrl[0], 0.4);  // the actuator holds the pose
  EXPECT_DOUBLE_EQ(state.time(), 0.0);
}

}  // namespace
}  // namespace gesture::sim
