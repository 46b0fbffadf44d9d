#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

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

// The home pose from the front camera must match the committed golden. llvmpipe frames are bit-identical for a
// fixed Mesa version; the tolerance absorbs other Mesa builds. Regenerate with GESTURE_UPDATE_GOLDENS=1 after a
// deliberate change to the robot or renderer, and look at the new image before committing it.
TEST(RendererTest, HomePoseMatchesGolden) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  const image::Image frame = RenderHome(model, {.width = 160, .height = 120, .camera = "front", .quality = Quality::kDraft});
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
