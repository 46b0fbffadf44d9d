// Every robots/<name>/ folder is checked the menagerie way: layout, URDF and MJCF agreeing joint by joint,
// 1 s of simulation under random in-range targets with no MuJoCo warning, and step tracking of each joint.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "sim/sim.h"

namespace gesture::sim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> RobotFolders() {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(fs::path(GESTURE_SOURCE_ROOT) / "robots")) {
    if (entry.is_directory()) out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string RobotName(const std::string& folder) { return fs::path(folder).filename().string(); }

class RobotTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::string folder() const { return GetParam(); }
  std::string file(const std::string& name) const { return folder() + "/" + name; }
  std::string robot_xml() const { return file(RobotName(folder()) + ".xml"); }
  std::string robot_urdf() const { return file(RobotName(folder()) + ".urdf"); }
};

TEST_P(RobotTest, FolderHasTheMenagerieLayout) {
  for (const std::string name : {"scene.xml", "README.md", "LICENSE"}) {
    EXPECT_TRUE(fs::exists(file(name))) << file(name);
  }
  EXPECT_TRUE(fs::exists(robot_xml())) << robot_xml();
  EXPECT_TRUE(fs::exists(robot_urdf())) << robot_urdf();
}

TEST_P(RobotTest, SceneHasHomeKeyframeCamerasEyeScreensAndVisualClasses) {
  const SimModel model = SimModel::Load(file("scene.xml"));
  const mjModel* m = model.get();
  EXPECT_GE(mj_name2id(m, mjOBJ_KEY, "home"), 0);
  EXPECT_GE(mj_name2id(m, mjOBJ_CAMERA, "front"), 0);
  EXPECT_GE(mj_name2id(m, mjOBJ_CAMERA, "three_quarter"), 0);
  EXPECT_GE(model.GeomId("left_eye_screen"), 0);
  EXPECT_GE(model.GeomId("right_eye_screen"), 0);
  int visual = 0, collision = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_group[g] == 2) {
      ++visual;
      EXPECT_EQ(m->geom_contype[g], 0) << "visual geom " << g << " collides";
      EXPECT_EQ(m->geom_conaffinity[g], 0) << "visual geom " << g << " collides";
    }
    if (m->geom_group[g] == 3) ++collision;
  }
  EXPECT_GT(visual, 0);
  EXPECT_GT(collision, 0);
}

// The URDF joint axis and origin, expressed in the parent link frame.
struct UrdfJointFrame {
  double axis[3];
  double pos[3];
};

UrdfJointFrame UrdfFrame(const urdf::Joint& joint) {
  const auto& o = joint.parent_to_joint_origin_transform;
  const urdf::Vector3 a = o.rotation * joint.axis;
  return {{a.x, a.y, a.z}, {o.position.x, o.position.y, o.position.z}};
}

TEST_P(RobotTest, UrdfAndMjcfAgreeOnJointsAxesOriginsAndLimits) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(robot_urdf());
  ASSERT_TRUE(urdf) << "urdfdom could not parse " << robot_urdf();
  const SimModel model = SimModel::Load(robot_xml());
  const mjModel* m = model.get();

  std::vector<std::string> urdf_moving;
  for (const auto& [name, joint] : urdf->joints_) {
    if (joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::PRISMATIC) urdf_moving.push_back(name);
  }
  std::vector<std::string> mjcf_names;
  for (const auto& j : model.joints()) mjcf_names.push_back(j.name);
  std::sort(urdf_moving.begin(), urdf_moving.end());
  std::sort(mjcf_names.begin(), mjcf_names.end());
  ASSERT_EQ(urdf_moving, mjcf_names);
  ASSERT_GE(mjcf_names.size(), 7u) << "at least base yaw, neck pitch/roll, eye roll and stroke per eye";

  for (const Joint& joint : model.joints()) {
    SCOPED_TRACE(joint.name);
    const auto& uj = *urdf->getJoint(joint.name);
    EXPECT_EQ(uj.type == urdf::Joint::REVOLUTE, joint.type == JointType::kRevolute);
    ASSERT_TRUE(uj.limits);
    EXPECT_NEAR(uj.limits->lower, joint.lower, 1e-6);
    EXPECT_NEAR(uj.limits->upper, joint.upper, 1e-6);
    EXPECT_GT(uj.limits->velocity, 0.0);
    EXPECT_GT(uj.limits->effort, 0.0);

    // MuJoCo's joint axis is in the child body frame: rotate it into the parent frame with the body quaternion.
    const int body = m->jnt_bodyid[joint.joint_id];
    mjtNum axis_parent[3];
    mju_rotVecQuat(axis_parent, m->jnt_axis + 3 * joint.joint_id, m->body_quat + 4 * body);
    const UrdfJointFrame frame = UrdfFrame(uj);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(frame.axis[k], axis_parent[k], 1e-6) << "axis component " << k;
      EXPECT_NEAR(frame.pos[k], m->body_pos[3 * body + k], 1e-6) << "origin component " << k;
    }
    // The position actuator spans the joint range and is force-limited by the URDF effort.
    ASSERT_GE(joint.actuator_id, 0) << "no position actuator";
    EXPECT_NEAR(m->actuator_ctrlrange[2 * joint.actuator_id], joint.lower, 1e-6);
    EXPECT_NEAR(m->actuator_ctrlrange[2 * joint.actuator_id + 1], joint.upper, 1e-6);
    EXPECT_TRUE(m->actuator_forcelimited[joint.actuator_id]);
    EXPECT_NEAR(m->actuator_forcerange[2 * joint.actuator_id + 1], uj.limits->effort, 1e-6);
  }
}

TEST_P(RobotTest, UrdfMovingLinksHaveInertials) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(robot_urdf());
  ASSERT_TRUE(urdf);
  for (const auto& [name, joint] : urdf->joints_) {
    if (joint->type == urdf::Joint::FIXED) continue;
    const auto link = urdf->getLink(joint->child_link_name);
    ASSERT_TRUE(link->inertial) << joint->child_link_name;
    EXPECT_GT(link->inertial->mass, 0.0) << joint->child_link_name;
  }
}

TEST_P(RobotTest, SimulatesOneSecondUnderRandomTargetsWithoutWarnings) {
  const SimModel model = SimModel::Load(file("scene.xml"));
  SimState state(model);
  state.ResetToKeyframe("home");
  std::mt19937 rng(1234);
  const int steps_per_target = static_cast<int>(std::lround(0.1 / model.timestep()));
  while (state.time() < 1.0 - 1e-9) {
    for (size_t j = 0; j < model.joints().size(); ++j) {
      const Joint& joint = model.joints()[j];
      state.SetTargetByIndex(static_cast<int>(j),
                             std::uniform_real_distribution<double>(joint.lower, joint.upper)(rng));
    }
    for (int s = 0; s < steps_per_target; ++s) state.Step();
  }
  EXPECT_NO_THROW(state.ThrowIfWarnings());
  for (size_t j = 0; j < model.joints().size(); ++j) {
    const Joint& joint = model.joints()[j];
    const double q = state.JointPositionByIndex(static_cast<int>(j));
    EXPECT_TRUE(std::isfinite(q));
    const double margin = 0.05 * (joint.upper - joint.lower);
    EXPECT_GE(q, joint.lower - margin) << joint.name;
    EXPECT_LE(q, joint.upper + margin) << joint.name;
  }
}

// Each joint, alone, steps from home to 60% of its upper limit: it must reach 90% of the step within 300 ms,
// overshoot by less than 15%, and settle within 5% by 1 s. (The README of each robot states its measured values.)
TEST_P(RobotTest, EachJointTracksAStepTarget) {
  const SimModel model = SimModel::Load(file("scene.xml"));
  for (size_t j = 0; j < model.joints().size(); ++j) {
    const Joint& joint = model.joints()[j];
    SCOPED_TRACE(joint.name);
    SimState state(model);
    state.ResetToKeyframe("home");
    const double start = state.JointPositionByIndex(static_cast<int>(j));
    const double target = 0.6 * joint.upper;
    state.SetTargetByIndex(static_cast<int>(j), target);
    double t90 = -1.0, peak = start;
    while (state.time() < 1.0 - 1e-9) {
      state.Step();
      const double q = state.JointPositionByIndex(static_cast<int>(j));
      peak = std::max(peak, q);
      if (t90 < 0 && (q - start) >= 0.9 * (target - start)) t90 = state.time();
    }
    const double step = target - start;
    EXPECT_GT(t90, 0.0) << "never reached 90%";
    EXPECT_LE(t90, 0.3);
    EXPECT_LT((peak - target) / step, 0.15) << "overshoot";
    EXPECT_NEAR(state.JointPositionByIndex(static_cast<int>(j)), target, 0.05 * std::abs(step));
    EXPECT_NO_THROW(state.ThrowIfWarnings());
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, RobotTest, ::testing::ValuesIn(RobotFolders()),
                         [](const auto& info) { return RobotName(info.param); });

}  // namespace
}  // namespace gesture::sim
