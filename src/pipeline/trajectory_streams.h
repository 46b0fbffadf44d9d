// What the render job keeps of the simulated trajectory instead of every 2 ms step (docs/rendering.md, "Memory"):
//  - trajectory.csv, written row by row as the simulation runs (the same bytes as sim::Trajectory::ToCsv);
//  - the motion at the video rate, for the BVH and ROS exports (interchange::JointMotionResampler: the same
//    frames as interchange::ResampleAtFps on the whole trajectory);
//  - the revolute joints' positions at sync_fps by linear interpolation between steps, for the synchrony scores
//    (the rule of sync::ResampleAtFps; at 60 fps, resampling this again at the scores' 30 and 60 fps gives the
//    values resampling every step would).
// A render::PlaybackObserver; what it holds grows with the video rate, not the physics rate.
//
//   TrajectoryStreams streams(model, dir + "trajectory.csv", 30.0);
//   render::Play(model, playback, render_params, source, {&streams});   // OnEnd commits trajectory.csv
//   interchange::JointMotion motion = streams.TakeVideoMotion();
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "interchange/joint_motion.h"
#include "render/playback.h"
#include "sim/sim.h"

namespace gesture::pipeline {

// Positions of some joints at a fixed rate (frame k at k / fps).
struct SampledPositions {
  double fps = 0.0;
  std::vector<std::string> names;
  std::vector<double> time_s;
  std::vector<std::vector<double>> position;  // [frame][joint]
};

class TrajectoryStreams : public render::PlaybackObserver {
 public:
  // csv_path: written through a temporary next to it, renamed by OnEnd. Throws Error "io.write".
  TrajectoryStreams(const sim::SimModel& model, const std::string& csv_path, double video_fps, double sync_fps = 60.0);
  ~TrajectoryStreams() override;  // removes the temporary when OnEnd did not run
  TrajectoryStreams(const TrajectoryStreams&) = delete;
  TrajectoryStreams& operator=(const TrajectoryStreams&) = delete;

  void OnStep(const sim::SimState& state) override;
  void OnEnd() override;  // flushes and commits trajectory.csv; throws Error "io.write"

  // After OnEnd.
  interchange::JointMotion TakeVideoMotion() { return std::move(video_).Finish(); }
  const SampledPositions& sync_positions() const { return sync_; }

 private:
  void Flush();
  void TakeSync(const std::vector<double>* next, double next_t);

  std::string csv_path_, temp_path_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  std::vector<double> q_, v_;
  interchange::JointMotionResampler video_;
  // Sync: revolute joint columns, the previous step's positions of them.
  std::vector<size_t> sync_columns_;
  SampledPositions sync_;
  std::vector<double> sync_q_, previous_sync_q_;
  double previous_t_ = 0.0;
  long steps_ = 0;
};

}  // namespace gesture::pipeline
