#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "core/error.h"

namespace gesture::render {
namespace {

const std::string kHaru = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/scene.xml";
const std::string kGolden = std::string(GESTURE_TEST_DATA) + "/render/haru_home_front_160x120.png";

image::Image RenderHome(const sim::SimModel& model, const RenderParams& params) {
  sim::SimState state(model);
  state.ResetToKeyframe("home");
  Renderer renderer(model, params);
  return renderer.Render(state);
}

image::Image RenderState(const sim::SimModel& model, const RenderParams& params, sim::SimState& state) {
  Renderer renderer(model, params);
  return renderer.Render(state);
}

// The home pose from the front camera must match the committed golden. llvmpipe frames are bit-identical for a
// fixed Mesa version; the tolerance absorbs other Mesa builds. Regenerate with GESTURE_UPDATE_GOLDENS=1 after a
// deliberate change to the robot or renderer, and look at the new image before committing it.
TEST(RendererTest, HomePoseMatchesGolden) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  const image::Image frame =
      RenderHome(model, {.width = 160, .height = 120, .camera = "front", .quality = Quality::kDraft});
  if (std::getenv("GESTURE_UPDATE_GOLDENS") != nullptr) {
    image::WritePng(kGolden, frame);
    GTEST_SKIP() << "golden rewritten: " << kGolden;
  }
  ASSERT_TRUE(std::filesystem::exists(kGolden)) << "missing golden; run with GESTURE_UPDATE_GOLDENS=1";
  const image::Image golden = image::ReadPng(kGolden);
  const image::ImageDiff diff = image::CompareImages(frame, golden, 24);
  EXPECT_LT(diff.mean_abs, 1.0);
  EXPECT_LT(diff.fraction_over, 0.005);
}

TEST(RendererTest, FramesAreDeterministicAndReviewQualityDiffers) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  const RenderParams draft{.width = 128, .height = 96, .camera = "three_quarter", .quality = Quality::kDraft};
  const image::Image a = RenderHome(model, draft);
  const image::Image b = RenderHome(model, draft);
  EXPECT_EQ(a.rgb, b.rgb);
  RenderParams review = draft;
  review.quality = Quality::kReview;
  const image::Image c = RenderHome(model, review);
  EXPECT_GT(image::CompareImages(a, c).mean_abs, 0.1) << "shadows/MSAA should change the frame";
}

// Draft draws the sky and the floor once and composites the moving robot over them by depth: every frame must be
// byte-identical to drawing the whole scene (the same look with static_background off), over poses that swing
// every joint through its range, from both cameras.
TEST(RendererTest, StaticBackgroundGivesTheSamePixelsAsTheWholeScene) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  for (const std::string camera : {"three_quarter", "front"}) {
    RenderParams composited{.width = 160, .height = 120, .camera = camera, .quality = Quality::kDraft};
    RenderParams whole = composited;
    whole.look = LookOf(Quality::kDraft);
    whole.look->static_background = false;
    Renderer a(model, composited);
    Renderer b(model, whole);
    ASSERT_TRUE(a.static_background());
    ASSERT_FALSE(b.static_background());
    sim::SimState state(model);
    state.ResetToKeyframe("home");
    for (int pose = 0; pose < 12; ++pose) {
      for (size_t j = 0; j < model.joints().size(); ++j) {
        state.SetJointPosition(model.joints()[j].name, 1.2 * std::sin(0.9 * pose + 1.7 * static_cast<double>(j)));
      }
      const image::Image fa = a.Render(state);
      const image::Image fb = b.Render(state);
      ASSERT_EQ(fa.rgb, fb.rgb) << camera << " pose " << pose;
      if (pose == 0) {
        sim::SimState home(model);
        home.ResetToKeyframe("home");
        EXPECT_GT(image::CompareImages(fa, b.Render(home)).mean_abs, 0.05) << "the pose should move the robot";
      }
    }
  }
  // Shadows and the reflection change the floor with the robot: review draws every frame whole.
  EXPECT_FALSE(Renderer(model, {.width = 64, .height = 48, .quality = Quality::kReview}).static_background());
}

// A static geom's colour override redraws the background.
TEST(RendererTest, StaticGeomColourRedrawsTheBackground) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  sim::SimState state(model);
  state.ResetToKeyframe("home");
  Renderer renderer(model, {.width = 160, .height = 120, .camera = "three_quarter"});
  ASSERT_TRUE(renderer.static_background());
  const image::Image plain = renderer.Render(state);
  renderer.SetGeomColor("floor", {0.1f, 0.8f, 0.1f, 1.0f});
  const image::Image green = renderer.Render(state);
  EXPECT_GT(image::CompareImages(plain, green, 24).fraction_over, 0.2);
  renderer.ClearGeomColors();
  EXPECT_EQ(renderer.Render(state).rgb, plain.rgb);
}

// Made and warmed up on one thread, rendering on another: the same frame as a renderer that never moved.
TEST(RendererTest, WarmedUpOnAnotherThreadRendersTheSameFrames) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  for (const Quality quality : {Quality::kDraft, Quality::kReview}) {
    const RenderParams params{.width = 128, .height = 96, .quality = quality};
    std::unique_ptr<Renderer> moved;
    std::thread maker([&] {
      moved = std::make_unique<Renderer>(model, params);
      moved->WarmUpAndRelease();
    });
    maker.join();
    EXPECT_EQ(moved->times().frames, 0) << "the warm-up frame is not counted";
    sim::SimState state(model);
    state.ResetToKeyframe("home");
    state.SetJointPosition(model.joints()[0].name, 0.3);
    const image::Image frame = moved->Render(state);
    moved.reset();  // freed on this thread
    EXPECT_EQ(frame.rgb, RenderState(model, params, state).rgb) << QualityName(quality);
  }
}

TEST(RendererTest, EyeScreenColourCanBeSetPerFrame) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  sim::SimState state(model);
  state.ResetToKeyframe("home");
  Renderer renderer(model, {.width = 160, .height = 120, .camera = "front"});
  const image::Image plain = renderer.Render(state);
  renderer.SetGeomColor("left_eye_screen", {1.0f, 0.0f, 0.0f, 1.0f});
  renderer.SetGeomColor("right_eye_screen", {1.0f, 0.0f, 0.0f, 1.0f});
  const image::Image red = renderer.Render(state);
  EXPECT_GT(image::CompareImages(plain, red, 16).fraction_over, 0.002);
  renderer.ClearGeomColors();
  EXPECT_EQ(renderer.Render(state).rgb, plain.rgb);
  EXPECT_THROW(renderer.SetGeomColor("no_such_geom", {1, 1, 1, 1}), Error);
}

TEST(RendererTest, UnknownCameraListsTheNamedOnes) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  try {
    Renderer renderer(model, {.camera = "overhead"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "render.camera");
    EXPECT_NE(e.message().find("three_quarter"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseQuality("ultra"), Error);
}

}  // namespace
}  // namespace gesture::render
