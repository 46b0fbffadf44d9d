#include "pipeline/trajectory_streams.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "core/file_util.h"

namespace gesture::pipeline {

namespace {

std::vector<std::string> JointNames(const sim::SimModel& model) {
  std::vector<std::string> names;
  for (const sim::Joint& j : model.joints()) names.push_back(j.name);
  return names;
}

constexpr size_t kFlushBytes = 1 << 20;

}  // namespace

TrajectoryStreams::TrajectoryStreams(const sim::SimModel& model, const std::string& csv_path, double video_fps,
                                     double sync_fps)
    : csv_path_(csv_path), temp_path_(TempPathFor(csv_path)), video_(JointNames(model), video_fps) {
  if (!(sync_fps > 0.0 && std::isfinite(sync_fps))) {
    throw Error("export.motion", "fps must be positive", {.field = "sync_fps"});
  }
  file_ = std::fopen(temp_path_.c_str(), "wb");
  if (file_ == nullptr) throw Error("io.write", "cannot write " + csv_path_ + ": " + std::strerror(errno));
  const std::vector<std::string> names = JointNames(model);
  buffer_ = sim::TrajectoryCsvHeader(names);
  q_.resize(names.size());
  v_.resize(names.size());
  sync_.fps = sync_fps;
  for (size_t j = 0; j < model.joints().size(); ++j) {
    if (model.joints()[j].type != sim::JointType::kRevolute) continue;
    sync_columns_.push_back(j);
    sync_.names.push_back(names[j]);
  }
  sync_q_.resize(sync_columns_.size());
}

TrajectoryStreams::~TrajectoryStreams() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::error_code ignored;
    std::filesystem::remove(temp_path_, ignored);
  }
}

void TrajectoryStreams::Flush() {
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
    throw Error("io.write", "cannot write " + csv_path_ + ": " + std::strerror(errno));
  }
  buffer_.clear();
}

// Frames of the sync series up to (not including) next_t: sync::ResampleAtFps's linear interpolation between the
// last step at or before the frame time (the previous one) and the next; with next == nullptr (the end), every
// frame up to the last step's time takes the last step.
void TrajectoryStreams::TakeSync(const std::vector<double>* next, double next_t) {
  for (;;) {
    const auto k = static_cast<long>(sync_.time_s.size());
    const double t = static_cast<double>(k) / sync_.fps;
    if (next != nullptr ? !(t < next_t)
                        : k > std::max(0L, static_cast<long>(std::floor(previous_t_ * sync_.fps + 1e-9)))) {
      break;
    }
    if (steps_ == 0) {  // before the first step: its positions
      sync_.position.push_back(*next);
    } else {
      std::vector<double> row = previous_sync_q_;
      if (next != nullptr && t > previous_t_) {
        const double span = next_t - previous_t_;
        const double a = span > 0.0 ? (t - previous_t_) / span : 0.0;
        for (size_t c = 0; c < row.size(); ++c) row[c] += a * ((*next)[c] - previous_sync_q_[c]);
      }
      sync_.position.push_back(std::move(row));
    }
    sync_.time_s.push_back(t);
  }
}

void TrajectoryStreams::OnStep(const sim::SimState& state) {
  const double t = state.time();
  for (size_t j = 0; j < q_.size(); ++j) {
    q_[j] = state.JointPositionByIndex(static_cast<int>(j));
    v_[j] = state.JointVelocityByIndex(static_cast<int>(j));
  }
  sim::AppendTrajectoryCsvRow(buffer_, t, q_, v_);
  if (buffer_.size() >= kFlushBytes) Flush();
  video_.Add(t, q_, v_);
  for (size_t c = 0; c < sync_columns_.size(); ++c) sync_q_[c] = q_[sync_columns_[c]];
  TakeSync(&sync_q_, t);
  previous_sync_q_.swap(sync_q_);
  sync_q_.resize(previous_sync_q_.size());
  previous_t_ = t;
  ++steps_;
}

void TrajectoryStreams::OnEnd() {
  if (file_ == nullptr) return;
  if (steps_ > 0) TakeSync(nullptr, 0.0);
  Flush();
  const bool failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed) {
    std::error_code ignored;
    std::filesystem::remove(temp_path_, ignored);
    throw Error("io.write", "cannot write " + csv_path_);
  }
  CommitTempFile(temp_path_, csv_path_);
}

}  // namespace gesture::pipeline
