#include "render/playback.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "render/video_writer.h"

namespace gesture::render {
namespace {

namespace fs = std::filesystem;
const std::string kFixture = std::string(GESTURE_TEST_DATA) + "/sim/two_joint.xml";

TEST(PlaybackTest, SimulatesRecordsAndRendersAtTheVideoRate) {
  const fs::path dir = fs::temp_directory_path() / ("gesture_playback_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const sim::SimModel model = sim::SimModel::Load(kFixture);
  PlaybackParams params{.duration_s = 1.0,
                        .fps = 20,
                        .video_path = (dir / "v.mp4").string(),
                        .contact_sheet_path = (dir / "sheet.png").string(),
                        .contact_sheet_frames = 4,
                        .snapshot_times = {0.5},
                        .snapshot_prefix = (dir / "snap_").string(),
                        .frame_motion = true};
  const PlaybackResult result =
      Play(model, params, {.width = 64, .height = 48, .camera = "free"}, [](double t, MotionCommand& command) {
        command.targets[0] = t < 0.5 ? 0.0 : 0.8;  // a step at 0.5 s
      });
  EXPECT_EQ(result.frames, 20);
  ASSERT_EQ(result.frame_times_s.size(), 20u);
  EXPECT_NEAR(result.frame_times_s[10], 0.5, 1e-9);
  EXPECT_EQ(result.trajectory.time_s.size(), 501u);  // every 2 ms step plus the initial state
  EXPECT_NEAR(result.trajectory.position.back()[0], 0.8, 0.1);
  // The step shows up as pixel motion after 0.5 s and not before.
  double before = 0, after = 0;
  for (int f = 1; f < 10; ++f) before += result.frame_motion[static_cast<size_t>(f)];
  for (int f = 11; f < 20; ++f) after += result.frame_motion[static_cast<size_t>(f)];
  EXPECT_EQ(before, 0.0);
  EXPECT_GT(after, 0.0);
  EXPECT_EQ(ProbeVideo(params.video_path).frames, 20);
  EXPECT_TRUE(fs::exists(params.contact_sheet_path));
  EXPECT_TRUE(fs::exists(dir / "snap_000500.png"));
  // Every stage that ran was timed; the encoder's CPU time comes from its process.
  EXPECT_GT(result.times.simulate_s, 0.0);
  EXPECT_GT(result.times.render_s, 0.0);
  EXPECT_GT(result.times.readback_s, 0.0);
  EXPECT_GT(result.times.observe_s, 0.0);
  EXPECT_GT(result.times.write_s, 0.0);
  EXPECT_GT(result.times.encode_cpu_s, 0.0);
  EXPECT_LE(result.times.setup_s + result.times.simulate_s + result.times.render_s + result.times.readback_s +
                result.times.observe_s + result.times.write_s + result.times.encode_wait_s,
            result.total_seconds + 1e-6)
      << "the calling thread's stages do not overlap";
  fs::remove_all(dir);
}

TEST(PlaybackTest, FrameMotionOnlyWhenAsked) {
  const sim::SimModel model = sim::SimModel::Load(kFixture);
  const PlaybackResult result = Play(model, {.duration_s = 0.2, .fps = 20},
                                     {.width = 32, .height = 32, .camera = "free"}, [](double, MotionCommand&) {});
  EXPECT_EQ(result.frames, 4);
  EXPECT_TRUE(result.frame_motion.empty());
  EXPECT_EQ(result.times.encode_cpu_s, 0.0) << "no video, no encoder";
}

TEST(PlaybackTest, SimulationOnlyNeedsNoRenderer) {
  const sim::SimModel model = sim::SimModel::Load(kFixture);
  const PlaybackResult result = Play(model, {.duration_s = 0.2, .render = false}, {},
                                     [](double, MotionCommand& command) { command.targets[1] = 0.02; });
  EXPECT_EQ(result.frames, 6);
  EXPECT_TRUE(result.frame_motion.empty());
  EXPECT_GT(result.trajectory.position.back()[1], 0.0);
}

}  // namespace
}  // namespace gesture::render
