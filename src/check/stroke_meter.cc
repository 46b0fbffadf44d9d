#include "check/stroke_meter.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "core/error.h"

namespace gesture::check {

namespace {

// PeakTime's rule (check/stroke.cc): a sample belongs to a window within 1e-9 s of its ends.
bool Before(double t, const StrokeWindow& w) { return t < w.begin_s - 1e-9; }
bool After(double t, const StrokeWindow& w) { return t > w.end_s + 1e-9; }

Error NoSamples(const StrokeWindow& w) {
  return Error("check.window", "no samples in [" + std::to_string(w.begin_s) + ", " + std::to_string(w.end_s) + "] s");
}

}  // namespace

StrokeMeter::StrokeMeter(std::vector<report::PlannedStroke> planned, const sim::SimModel& model,
                         StrokeMeterParams params)
    : planned_(std::move(planned)), params_(params) {
  const auto& joints = model.joints();
  for (const report::PlannedStroke& p : planned_) {
    const auto it =
        std::find_if(joints.begin(), joints.end(), [&](const sim::Joint& j) { return j.name == p.stroke_joint; });
    if (it == joints.end()) throw UnknownStrokeJoint(p);
    sim_.push_back({.window = MeasureWindow(p, params_.measure), .column = static_cast<size_t>(it - joints.begin())});
  }
  frames_.resize(planned_.size());
  by_begin_.resize(planned_.size());
  for (size_t i = 0; i < by_begin_.size(); ++i) by_begin_[i] = i;
  std::stable_sort(by_begin_.begin(), by_begin_.end(),
                   [&](size_t a, size_t b) { return sim_[a].window.begin_s < sim_[b].window.begin_s; });
  q_.resize(joints.size());
}

void StrokeMeter::SimSample(SimWindow& w, double t, double q) const {
  const double d = q - reference_q_[w.column];
  const double value = w.window.direction == 0 ? std::abs(d) : w.window.direction * d;
  if (!w.found || value > w.best_value) {
    w.found = true;
    w.best_t = t;
    w.best_value = value;
  }
}

void StrokeMeter::OnStep(const sim::SimState& state) {
  const double t = state.time();
  for (size_t j = 0; j < q_.size(); ++j) q_[j] = state.JointPositionByIndex(static_cast<int>(j));
  const double rest = params_.measure.rest_time_s;
  if (!sim_reference_known_ && t >= rest) {
    // NearestIndex: the first sample at or after the rest time, or the one before it when not farther.
    reference_q_ = (steps_ > 0 && rest - previous_t_ <= t - rest) ? previous_q_ : q_;
    sim_reference_known_ = true;
    for (SimWindow& w : sim_) {
      for (const auto& [pt, pq] : w.pending) SimSample(w, pt, pq);
      w.pending = {};
    }
  }
  while (sim_next_ < by_begin_.size() && !Before(t, sim_[by_begin_[sim_next_]].window)) {
    sim_open_.push_back(by_begin_[sim_next_++]);
  }
  for (size_t k = 0; k < sim_open_.size();) {
    SimWindow& w = sim_[sim_open_[k]];
    if (After(t, w.window)) {
      sim_open_.erase(sim_open_.begin() + static_cast<long>(k));
      continue;
    }
    if (sim_reference_known_) {
      SimSample(w, t, q_[w.column]);
    } else {
      w.pending.emplace_back(t, q_[w.column]);
    }
    ++k;
  }
  previous_q_.swap(q_);
  q_.resize(previous_q_.size());
  previous_t_ = t;
  ++steps_;
}

void StrokeMeter::OnFrame(double t, const image::Image& frame) {
  if (params_.thumbnail_factor <= 0) return;
  auto thumbnail = std::make_shared<const image::Image>(image::Downscale(frame, params_.thumbnail_factor));
  const size_t index = frame_times_s_.size();
  frame_times_s_.push_back(t);
  rest_difference_.push_back(0.0);
  if (reference_) {
    ProcessFrame(index, thumbnail);
    return;
  }
  const double rest = params_.measure.rest_time_s;
  if (t < rest) {
    pending_.emplace_back(index, std::move(thumbnail));
    return;
  }
  reference_ = (index > 0 && rest - frame_times_s_[index - 1] <= t - rest) ? pending_.back().second : thumbnail;
  auto pending = std::move(pending_);
  pending_ = {};
  for (const auto& [i, th] : pending) ProcessFrame(i, th);
  ProcessFrame(index, thumbnail);
}

void StrokeMeter::ProcessFrame(size_t index, const Thumbnail& thumbnail) {
  rest_difference_[index] = image::CompareImages(*reference_, *thumbnail).mean_abs;
  const double t = frame_times_s_[index];
  while (frame_next_ < by_begin_.size() && !Before(t, sim_[by_begin_[frame_next_]].window)) {
    frame_open_.push_back(by_begin_[frame_next_++]);
  }
  for (size_t k = 0; k < frame_open_.size();) {
    const size_t g = frame_open_[k];
    FrameWindow& w = frames_[g];
    if (w.found && index == w.best + 1) w.after = thumbnail;
    if (After(t, sim_[g].window)) {
      CloseFrameWindow(g);
      frame_open_.erase(frame_open_.begin() + static_cast<long>(k));
      continue;
    }
    if (!w.found || rest_difference_[index] > w.best_value) {
      w.found = true;
      w.best = index;
      w.best_value = rest_difference_[index];
      w.before = previous_;
      w.at = thumbnail;
      w.after = nullptr;
    }
    ++k;
  }
  previous_ = thumbnail;
}

void StrokeMeter::CloseFrameWindow(size_t g) {
  FrameWindow& w = frames_[g];
  w.closed = true;
  if (!w.found) return;
  w.stroke_s = FrameStrokeTime(frame_times_s_, rest_difference_, sim_[g].window);
  if (params_.keep_stroke_frames) {
    // The frame nearest the measured stroke as the pipeline picks it (from the stroke in ms; the earlier on a
    // tie only when strictly nearer): it is best - 1, best or best + 1, since the refined peak moves by at most
    // half a frame.
    std::vector<std::pair<size_t, Thumbnail>> candidates;
    if (w.best > 0 && w.before) candidates.emplace_back(w.best - 1, w.before);
    candidates.emplace_back(w.best, w.at);
    if (w.after) candidates.emplace_back(w.best + 1, w.after);
    const double t = (1000.0 * w.stroke_s) / 1000.0;
    size_t c = 0;
    while (c + 1 < candidates.size() && frame_times_s_[candidates[c].first] < t) ++c;
    if (c > 0 && t - frame_times_s_[candidates[c - 1].first] < frame_times_s_[candidates[c].first] - t) --c;
    w.stroke_frame = candidates[c].second;
    w.stroke_frame_t = frame_times_s_[candidates[c].first];
  }
  w.before = w.at = w.after = nullptr;
}

void StrokeMeter::OnEnd() {
  if (ended_) return;
  ended_ = true;
  if (!sim_reference_known_ && steps_ > 0) {  // every sample before the rest time: the last one is nearest
    reference_q_ = previous_q_;
    sim_reference_known_ = true;
    for (SimWindow& w : sim_) {
      for (const auto& [pt, pq] : w.pending) SimSample(w, pt, pq);
      w.pending = {};
    }
  }
  if (!reference_ && !pending_.empty()) {
    reference_ = pending_.back().second;
    auto pending = std::move(pending_);
    pending_ = {};
    for (const auto& [i, th] : pending) ProcessFrame(i, th);
  }
  for (size_t g = 0; g < frames_.size(); ++g) {
    if (!frames_[g].closed) CloseFrameWindow(g);
  }
  frame_open_.clear();
  sim_open_.clear();
  previous_ = nullptr;
}

report::TimingReport StrokeMeter::Report(double fps) const {
  if (!ended_) throw Error("check.window", "the playback has not ended");
  const bool have_frames = !frame_times_s_.empty();
  std::vector<double> sim_s, frame_s;
  for (size_t g = 0; g < planned_.size(); ++g) {
    if (steps_ == 0) throw Error("check.window", "no trajectory for the stroke joint");
    if (!sim_[g].found) throw NoSamples(sim_[g].window);
    sim_s.push_back(sim_[g].best_t);
    if (have_frames) {
      if (!frames_[g].found) throw NoSamples(sim_[g].window);
      frame_s.push_back(frames_[g].stroke_s);
    }
  }
  return AssembleTimingReport(planned_, sim_s, frame_s, fps, params_.measure);
}

const image::Image* StrokeMeter::stroke_frame(size_t gesture) const {
  return gesture < frames_.size() ? frames_[gesture].stroke_frame.get() : nullptr;
}

double StrokeMeter::stroke_frame_time_s(size_t gesture) const {
  return gesture < frames_.size() && frames_[gesture].stroke_frame ? frames_[gesture].stroke_frame_t : 0.0;
}

size_t StrokeMeter::held_thumbnails() const {
  std::set<const image::Image*> held;
  auto add = [&](const Thumbnail& t) {
    if (t) held.insert(t.get());
  };
  add(reference_);
  add(previous_);
  for (const auto& p : pending_) add(p.second);
  for (const FrameWindow& w : frames_) {
    add(w.before);
    add(w.at);
    add(w.after);
    add(w.stroke_frame);
  }
  return held.size();
}

}  // namespace gesture::check
