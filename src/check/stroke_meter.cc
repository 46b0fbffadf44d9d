#include "check/stroke_meter.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <span>
#include <string>

#include "core/error.h"

namespace gesture::check {

namespace {

// PeakTime's rule (check/stroke.cc): a sample belongs to a window within 1e-9 s of its ends.
bool Before(double t, const StrokeWindow& w) { return t < w.begin_s - 1e-9; }
bool After(double t, const StrokeWindow& w) { return t > w.end_s + 1e-9; }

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
  for (size_t g = 0; g < planned_.size(); ++g) {
    const int joint = static_cast<int>(sim_[g].column);
    const PixelPose* pose = params_.pixel_witness ? &params_.pixel_witness->ForClip(planned_[g].clip) : nullptr;
    auto it =
        std::find_if(slots_.begin(), slots_.end(), [&](const Slot& s) { return s.pose == pose && s.joint == joint; });
    if (it == slots_.end()) it = slots_.insert(slots_.end(), {.pose = pose, .joint = joint});
    slot_of_gesture_.push_back(static_cast<size_t>(it - slots_.begin()));
  }
  estimate_.resize(slots_.size());
  moved_pixels_.resize(slots_.size());
  frames_.resize(planned_.size());
  by_begin_.resize(planned_.size());
  for (size_t i = 0; i < by_begin_.size(); ++i) by_begin_[i] = i;
  std::stable_sort(by_begin_.begin(), by_begin_.end(),
                   [&](size_t a, size_t b) { return sim_[a].window.begin_s < sim_[b].window.begin_s; });
  for (const size_t g : by_begin_)
    latest_end_by_begin_.push_back(std::max(
        latest_end_by_begin_.empty() ? sim_[g].window.end_s : latest_end_by_begin_.back(), sim_[g].window.end_s));
  q_.resize(joints.size());
}

void StrokeMeter::OnStep(const sim::SimState& state) {
  const double t = state.time();
  for (size_t j = 0; j < q_.size(); ++j) q_[j] = state.JointPositionByIndex(static_cast<int>(j));
  const double rest = params_.measure.rest_time_s;
  if (!sim_reference_known_ && t >= rest) {
    // NearestIndex: the first sample at or after the rest time, or the one before it when not farther.
    reference_q_ = (steps_ > 0 && rest - previous_t_ <= t - rest) ? previous_q_ : q_;
    sim_reference_known_ = true;
  }
  while (sim_next_ < by_begin_.size() && !Before(t, sim_[by_begin_[sim_next_]].window)) {
    SimWindow& w = sim_[by_begin_[sim_next_++]];
    if (steps_ > 0) {  // the sample before the window, to interpolate an arrival at its start
      w.times.push_back(previous_t_);
      w.q.push_back(previous_q_[w.column]);
    }
    sim_open_.push_back(by_begin_[sim_next_ - 1]);
  }
  for (size_t k = 0; k < sim_open_.size();) {
    SimWindow& w = sim_[sim_open_[k]];
    if (After(t, w.window)) {
      sim_open_.erase(sim_open_.begin() + static_cast<long>(k));
      continue;
    }
    w.times.push_back(t);
    w.q.push_back(q_[w.column]);
    ++k;
  }
  previous_q_.swap(q_);
  q_.resize(previous_q_.size());
  previous_t_ = t;
  ++steps_;
}

double StrokeMeter::SimStroke(const SimWindow& w) const {
  std::vector<double> value(w.q.size());
  for (size_t i = 0; i < value.size(); ++i) {
    const double d = w.q[i] - reference_q_[w.column];
    value[i] = InStrokeDirection(d, w.window.direction);
  }
  return StrokeInstant(w.times, value, w.window);
}

bool StrokeMeter::WantsLabels(double t) const {
  if (!params_.pixel_witness) return false;
  if (!frame_reference_known_) return true;
  // The window's frames and the one before it (an arrival at the window's start is interpolated from it):
  // 50 ms covers a frame period down to 20 fps.
  // Of the windows that begin early enough, the one that ends last decides: O(log n) a frame.
  const auto begun = std::partition_point(by_begin_.begin(), by_begin_.end(),
                                          [&](size_t g) { return t >= sim_[g].window.begin_s - 0.05 - 1e-9; });
  return begun != by_begin_.begin() &&
         t <= latest_end_by_begin_[static_cast<size_t>(begun - by_begin_.begin()) - 1] + 1e-9;
}

void StrokeMeter::OnLabels(double t, const image::LabelImage& labels) {
  if (!params_.pixel_witness) return;
  const PixelWitness& witness = *params_.pixel_witness;
  witness.rest().CheckSize(labels);  // every model of a witness is calibrated at one size
  frame_times_s_.push_back(t);
  moments_.push_back(witness.parts().Measure(labels));
  for (size_t slot = 0; slot < slots_.size(); ++slot) {
    estimate_[slot].push_back(0.0);
    moved_pixels_[slot].push_back(witness.parts().MovedPixels(moments_.back(), slots_[slot].joint));
  }
  labels_waiting_ = true;
}

void StrokeMeter::OnFrame(double t, const image::Image& frame) {
  if (!labels_waiting_) return;  // frames are measured from their label images
  labels_waiting_ = false;
  Thumbnail thumbnail;
  if (params_.keep_stroke_frames) {
    thumbnail = std::make_shared<const image::Image>(image::Downscale(frame, std::max(1, params_.thumbnail_factor)));
  }
  const size_t index = frame_times_s_.size() - 1;
  if (frame_reference_known_) {
    ProcessFrame(index, thumbnail);
    return;
  }
  const double rest = params_.measure.rest_time_s;
  if (t < rest) {
    pending_.emplace_back(index, std::move(thumbnail));
    return;
  }
  // NearestIndex: this frame, or the one before it when not farther from the rest time.
  const size_t reference = (index > 0 && rest - frame_times_s_[index - 1] <= t - rest) ? index - 1 : index;
  SetFrameReference(reference);
  auto pending = std::move(pending_);
  pending_ = {};
  for (const auto& [i, th] : pending) ProcessFrame(i, th);
  ProcessFrame(index, thumbnail);
}

void StrokeMeter::SetFrameReference(size_t index) {
  for (Slot& slot : slots_) slot.reference = params_.pixel_witness->rest().Estimate(moments_[index], slot.joint);
  frame_reference_known_ = true;
}

double StrokeMeter::FrameValue(size_t gesture, size_t index) const {
  const size_t slot = slot_of_gesture_[gesture];
  return InStrokeDirection(estimate_[slot][index] - slots_[slot].reference, sim_[gesture].window.direction);
}

void StrokeMeter::ProcessFrame(size_t index, const Thumbnail& thumbnail) {
  for (size_t slot = 0; slot < slots_.size(); ++slot) {
    estimate_[slot][index] = slots_[slot].pose->Estimate(moments_[index], slots_[slot].joint);
  }
  moments_[index] = {};
  const double t = frame_times_s_[index];
  if (thumbnail) recent_.emplace_back(index, thumbnail);
  while (frame_next_ < by_begin_.size() && !Before(t, sim_[by_begin_[frame_next_]].window)) {
    frame_open_.push_back(by_begin_[frame_next_++]);
  }
  for (size_t k = 0; k < frame_open_.size();) {
    const size_t g = frame_open_[k];
    FrameWindow& w = frames_[g];
    if (After(t, sim_[g].window)) {
      CloseFrameWindow(g);
      frame_open_.erase(frame_open_.begin() + static_cast<long>(k));
      continue;
    }
    const double value = FrameValue(g, index);
    if (!w.found || value > w.best_value) {
      w.found = true;
      w.best = index;
      w.best_value = value;
    }
    ++k;
  }
  // Thumbnails only while a window that is open or yet to open may pick them (a stroke frame is within half a
  // frame of its window), and the newest.
  double needed_from = frame_next_ < by_begin_.size() ? sim_[by_begin_[frame_next_]].window.begin_s : t;
  for (const size_t g : frame_open_) needed_from = std::min(needed_from, sim_[g].window.begin_s);
  while (recent_.size() > 1 && frame_times_s_[recent_[1].first] <= needed_from) recent_.pop_front();
}

bool StrokeMeter::HiddenInWindow(size_t g) const {
  // Anywhere in the window, not only at the peak: a part that hides near its extreme drags the estimate's peak to
  // where it was last seen.
  const size_t slot = slot_of_gesture_[g];
  const double least = params_.min_visible_share * slots_[slot].pose->pose_moved_pixels(slots_[slot].joint);
  const SampleRange in = WindowSamples(frame_times_s_, sim_[g].window);
  for (size_t i = in.begin; i < in.end; ++i) {
    if (moved_pixels_[slot][i] < least) return true;
  }
  return false;
}

void StrokeMeter::CloseFrameWindow(size_t g) {
  FrameWindow& w = frames_[g];
  w.closed = true;
  const PixelPose& pose = *slots_[slot_of_gesture_[g]].pose;
  const int joint = slots_[slot_of_gesture_[g]].joint;
  if (!pose.visible(joint)) {
    w.stroke.reason = report::kFrameReasonNotVisible;
  } else if (!w.found) {
    w.stroke.reason = report::kFrameReasonNoFrame;
  } else if (HiddenInWindow(g)) {
    w.stroke.reason = report::kFrameReasonOccluded;
  } else if (std::abs(pose.band_gain() - 1.0) > params_.max_band_error ||
             sim_[g].window.top_share * w.best_value * pose.separable_per_unit(joint) < params_.min_arrival_px) {
    w.stroke.reason = report::kFrameReasonBelowResolution;
  } else {
    const SampleRange r = StrokeSamples(frame_times_s_, sim_[g].window);
    std::vector<double> value(r.end - r.begin);
    for (size_t i = 0; i < value.size(); ++i) value[i] = FrameValue(g, r.begin + i);
    w.stroke.time_s = StrokeInstant(std::span(frame_times_s_).subspan(r.begin, value.size()), value, sim_[g].window);
  }
  if (params_.keep_stroke_frames && w.found && !recent_.empty()) {
    // The frame nearest the measured stroke (the window's peak frame when there is none) as the pipeline picks
    // it: from the stroke in ms, the earlier on a tie only when strictly nearer.
    const double t = (1000.0 * w.stroke.time_s.value_or(frame_times_s_[w.best])) / 1000.0;
    size_t c = 0;
    while (c + 1 < recent_.size() && frame_times_s_[recent_[c].first] < t) ++c;
    if (c > 0 && t - frame_times_s_[recent_[c - 1].first] < frame_times_s_[recent_[c].first] - t) --c;
    w.stroke_frame = recent_[c].second;
    w.stroke_frame_t = frame_times_s_[recent_[c].first];
  }
}

void StrokeMeter::OnEnd() {
  if (ended_) return;
  ended_ = true;
  if (!sim_reference_known_ && steps_ > 0) {  // every sample before the rest time: the last one is nearest
    reference_q_ = previous_q_;
    sim_reference_known_ = true;
  }
  if (!frame_reference_known_ && !pending_.empty()) {  // every frame before the rest time: the last is nearest
    SetFrameReference(pending_.back().first);
    auto pending = std::move(pending_);
    pending_ = {};
    for (const auto& [i, th] : pending) ProcessFrame(i, th);
  }
  if (params_.pixel_witness) {
    for (size_t g = 0; g < frames_.size(); ++g) {
      if (!frames_[g].closed) CloseFrameWindow(g);
    }
  }
  frame_open_.clear();
  sim_open_.clear();
  recent_.clear();
}

report::TimingReport StrokeMeter::Report(double fps) const {
  if (!ended_) throw Error("check.window", "the playback has not ended");
  const bool have_frames = !frame_times_s_.empty();
  std::vector<double> sim_s;
  std::vector<FrameStroke> frame_strokes;
  for (size_t g = 0; g < planned_.size(); ++g) {
    if (steps_ == 0) throw Error("check.window", "no trajectory for the stroke joint");
    sim_s.push_back(SimStroke(sim_[g]));
    if (have_frames) frame_strokes.push_back(frames_[g].stroke);
  }
  return AssembleTimingReport(planned_, sim_s, frame_strokes, fps, params_.measure);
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
  for (const auto& p : recent_) add(p.second);
  for (const auto& p : pending_) add(p.second);
  for (const FrameWindow& w : frames_) add(w.stroke_frame);
  return held.size();
}

}  // namespace gesture::check
