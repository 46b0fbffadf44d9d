#include "check/pixel_pose.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/emotion.h"
#include "core/error.h"
#include "render/renderer.h"

namespace gesture::check {
namespace {

const std::string kHaru = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/scene.xml";

// The label of a geom of `body` (labels are geom id + 1).
uint16_t LabelOf(const sim::SimModel& model, const std::string& body) {
  const auto& bodies = model.bodies();
  const int id = static_cast<int>(
      std::find_if(bodies.begin(), bodies.end(), [&](const sim::Body& b) { return b.name == body; }) - bodies.begin());
  const auto& geoms = model.geom_bodies();
  return static_cast<uint16_t>(std::find(geoms.begin(), geoms.end(), id) - geoms.begin() + 1);
}

void Block(image::LabelImage& labels, int left, int width, uint16_t label) {
  for (int y = 2; y < 6; ++y) {
    for (int x = std::max(0, left); x < std::min(labels.width, left + width); ++x) {
      labels.labels[static_cast<size_t>(y * labels.width + x)] = label;
    }
  }
}

// Without GL: the torso a block that moves with base_yaw, the head a block on it that moves with base_yaw and
// neck_pitch, one pixel per 0.01 rad each.
image::LabelImage TwoBlocks(const sim::SimModel& model, sim::SimState& state) {
  image::LabelImage labels(120, 8);
  const int yaw = static_cast<int>(std::lround(state.JointPosition("base_yaw") / 0.01));
  const int pitch = static_cast<int>(std::lround(state.JointPosition("neck_pitch") / 0.01));
  Block(labels, 30 + yaw, 8, LabelOf(model, "body_link"));
  Block(labels, 60 + yaw + pitch, 6, LabelOf(model, "head_link"));
  return labels;
}

// The head moves with both joints; the estimate gives each joint its own share (a projection on the pitch's
// image direction alone would read the turn as pitch).
TEST(PixelPoseTest, SeparatesAJointFromTheJointsAboveIt) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  const PixelParts parts(model);
  sim::SimState state(model);
  state.ResetToKeyframe("home");
  const PixelPose pose = PixelPose::Calibrate(parts, state, [&](sim::SimState& s) { return TwoBlocks(model, s); });
  state.SetJointPosition("neck_pitch", 0.2);
  state.SetJointPosition("base_yaw", -0.3);
  const PartMoments m = parts.Measure(TwoBlocks(model, state));
  const int pitch = model.JointIndex("neck_pitch"), yaw = model.JointIndex("base_yaw");
  EXPECT_NEAR(pose.Estimate(m, pitch), 0.2, 0.005);
  EXPECT_NEAR(pose.Estimate(m, yaw), -0.3, 0.005);
  EXPECT_NEAR(pose.Estimate(m, model.JointIndex("neck_roll")), 0.0, 1e-9);
  EXPECT_TRUE(pose.visible(pitch));
  EXPECT_FALSE(pose.visible(model.JointIndex("neck_roll")));  // TwoBlocks never shows it
  EXPECT_NEAR(pose.probe_pixels(pitch), 5.0, 1e-9);           // 0.05 rad = 5 px
  EXPECT_EQ(pose.pose_moved_pixels(pitch), 24);               // the head block
  EXPECT_EQ(pose.pose_moved_pixels(yaw), 56);                 // torso and head
  EXPECT_EQ(parts.MovedPixels(m, yaw), 56);
}

// On the real robot, rendered: the joints that move the head and body are seen, an eye's roll about its own
// axis is not, and a pose is read back from its segmentation.
TEST(PixelPoseTest, ReadsHaruPosesFromItsSegmentation) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  render::Renderer renderer(model, {.width = 160, .height = 120, .camera = "three_quarter"});
  const PixelParts parts(model);
  sim::SimState state(model);
  state.ResetToKeyframe("home");
  const PixelPose pose =
      PixelPose::Calibrate(parts, state, [&](sim::SimState& s) { return renderer.RenderLabels(s, 1); });
  for (const char* joint : {"base_yaw", "neck_pitch", "neck_roll"}) {
    EXPECT_TRUE(pose.visible(model.JointIndex(joint))) << joint << " " << pose.probe_pixels(model.JointIndex(joint));
  }
  EXPECT_FALSE(pose.visible(model.JointIndex("left_eye_roll"))) << pose.probe_pixels(model.JointIndex("left_eye_roll"));
  state.SetJointPosition("neck_pitch", 0.12);
  state.SetJointPosition("neck_roll", -0.08);
  const PartMoments m = parts.Measure(renderer.RenderLabels(state, 1));
  EXPECT_NEAR(pose.Estimate(m, model.JointIndex("neck_pitch")), 0.12, 0.03);
  EXPECT_NEAR(pose.Estimate(m, model.JointIndex("neck_roll")), -0.08, 0.03);
  EXPECT_NEAR(pose.Estimate(m, model.JointIndex("base_yaw")), 0.0, 0.03);
}

// The witness keeps a model per clip, about the clip's own stroke pose, and checks that it reads the top of the
// stroke: a nod's pitch it reads at about its true size.
TEST(PixelPoseTest, CalibratesAModelAboutEachClipsStrokePose) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  render::Renderer renderer(model, {.width = 160, .height = 120, .camera = "three_quarter"});
  const animation::Library library =
      animation::LoadLibrary({.index_path = std::string(GESTURE_SOURCE_ROOT) + "/animations/library.json",
                              .urdf_path = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/haru.urdf"});
  const std::vector<animation::ClipPtr> clips = library.ClipsFor(Emotion::kJoy, "high");
  ASSERT_FALSE(clips.empty());
  const PixelWitness witness =
      CalibratePixelWitness(model, clips, [&](sim::SimState& s) { return renderer.RenderLabels(s, 1); });
  EXPECT_EQ(witness.clip_count(), clips.size());
  const PixelPose& nod = witness.ForClip(clips[0]->name());
  EXPECT_NE(&nod, &witness.rest());
  EXPECT_EQ(&witness.ForClip("no_such_clip"), &witness.rest());
  const int pitch = model.JointIndex("neck_pitch");
  EXPECT_NEAR(nod.pose_position(pitch), clips[0]->Sample(clips[0]->sync().stroke).values[0], 1e-9);
  EXPECT_NEAR(nod.band_gain(), 1.0, 0.3);
  EXPECT_EQ(witness.rest().band_gain(), 1.0);
}

TEST(PixelPoseTest, RejectsAViewWithoutTheRobotAndLabelsOfAnotherSize) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  const PixelParts parts(model);
  sim::SimState state(model);
  try {
    PixelPose::Calibrate(parts, state, [](sim::SimState&) { return image::LabelImage(8, 8); });
    FAIL() << "expected check.pixel_pose";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "check.pixel_pose");
    EXPECT_NE(std::string(e.what()).find("shows no part of the robot"), std::string::npos) << e.what();
  }
  int calls = 0;
  try {
    PixelPose::Calibrate(
        parts, state, [&](sim::SimState& s) { return ++calls == 1 ? TwoBlocks(model, s) : image::LabelImage(40, 8); });
    FAIL() << "expected check.pixel_pose";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "check.pixel_pose");
    EXPECT_NE(std::string(e.what()).find("40x8 label image against a calibration at 120x8"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gesture::check
