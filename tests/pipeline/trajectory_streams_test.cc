#include "pipeline/trajectory_streams.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>

#include <filesystem>

#include "core/file_util.h"
#include "sync_metrics/scores.h"

namespace gesture::pipeline {
namespace {

namespace fs = std::filesystem;

const std::string kHaru = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/scene.xml";

// Streamed step by step, trajectory.csv, the video-rate motion and the synchrony scores are exactly what the
// kept trajectory gives (sim::Trajectory::ToCsv, interchange::ResampleAtFps, sync::ComputeSyncScores on every
// step), so renders do not change while their memory stops growing with the clip.
TEST(TrajectoryStreamsTest, SameOutputsAsTheKeptTrajectory) {
  const fs::path dir = fs::temp_directory_path() / ("trajectory_streams_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string csv = (dir / "trajectory.csv").string();
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  const int neck = model.JointIndex("neck_pitch");
  const int yaw = model.JointIndex("base_yaw");
  const double fps = 24.0;  // not a divisor of the 500 Hz physics rate
  render::PlaybackResult kept;
  {
    TrajectoryStreams streams(model, csv, fps);
    kept = render::Play(model, {.duration_s = 3.0, .render = false}, {},
                        [&](double t, render::MotionCommand& command) {
                          command.targets[static_cast<size_t>(neck)] = 0.3 * std::sin(2.0 * M_PI * 1.3 * t);
                          command.targets[static_cast<size_t>(yaw)] = 0.5 * std::sin(2.0 * M_PI * 0.7 * t);
                        },
                        {&streams});
    ASSERT_EQ(kept.trajectory.time_s.size(), 1501u);
    EXPECT_EQ(ReadFile(csv), kept.trajectory.ToCsv());

    const interchange::JointMotion streamed = streams.TakeVideoMotion();
    const interchange::JointMotion batch = interchange::ResampleAtFps(
        kept.trajectory.joint_names, kept.trajectory.time_s, kept.trajectory.position, kept.trajectory.velocity, fps);
    EXPECT_EQ(streamed.time_s, batch.time_s);
    EXPECT_EQ(streamed.position, batch.position);
    EXPECT_EQ(streamed.velocity, batch.velocity);

    // Clicks every 0.4 s as the audio; the revolute joints of every step versus the 60 fps stream.
    const int rate = 22050;
    std::vector<float> mono(static_cast<size_t>(3.0 * rate), 0.0f);
    for (double c = 0.2; c < 2.9; c += 0.4) {
      for (int i = 0; i < 200; ++i)
        mono[static_cast<size_t>(c * rate) + static_cast<size_t>(i)] = (i % 2 ? 0.8f : -0.8f);
    }
    std::vector<std::string> names;
    std::vector<size_t> columns;
    for (size_t j = 0; j < model.joints().size(); ++j) {
      if (model.joints()[j].type != sim::JointType::kRevolute) continue;
      names.push_back(model.joints()[j].name);
      columns.push_back(j);
    }
    std::vector<std::vector<double>> positions;
    for (const auto& row : kept.trajectory.position) {
      std::vector<double> r;
      for (size_t c : columns) r.push_back(row[c]);
      positions.push_back(std::move(r));
    }
    const SampledPositions& sync = streams.sync_positions();
    EXPECT_EQ(sync.names, names);
    const sync::SyncScores every_step = sync::ComputeSyncScores(mono, rate, names, kept.trajectory.time_s, positions);
    const sync::SyncScores streamed_scores =
        sync::ComputeSyncScores(mono, rate, sync.names, sync.time_s, sync.position);
    ASSERT_TRUE(every_step.beat_consistency.has_value());
    EXPECT_EQ(streamed_scores.beat_consistency, every_step.beat_consistency);
    EXPECT_EQ(streamed_scores.beat_align, every_step.beat_align);
    EXPECT_EQ(streamed_scores.kinetic_beats_s, every_step.kinetic_beats_s);
    EXPECT_EQ(streamed_scores.bc_motion_beats, every_step.bc_motion_beats);
    ASSERT_TRUE(every_step.beat_align_control.has_value());
    EXPECT_EQ(streamed_scores.beat_consistency_control, every_step.beat_consistency_control);
    EXPECT_EQ(streamed_scores.beat_align_control, every_step.beat_align_control);
    // 60 fps, not 500 Hz: what is kept grows with the video rate.
    EXPECT_EQ(sync.time_s.size(), 181u);
  }
  fs::remove_all(dir);
}

// A playback that fails before its end leaves no trajectory.csv and no temporary.
TEST(TrajectoryStreamsTest, NoFileWithoutTheEnd) {
  const fs::path dir = fs::temp_directory_path() / ("trajectory_streams_fail_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  {
    TrajectoryStreams streams(model, (dir / "trajectory.csv").string(), 30.0);
    sim::SimState state(model);
    streams.OnStep(state);
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gesture::pipeline
