// The stroke measurement of MeasureTimings, done while the playback runs, so a long render keeps neither its
// trajectory nor its frames for it (docs/rendering.md, "Memory"). A render::PlaybackObserver that keeps
//  - of the simulation: the running peak of each gesture's window (the samples of a window are only buffered
//    while the rest sample is not known yet, i.e. before MeasureParams::rest_time_s);
//  - of the frames: one number per frame, the mean-abs difference of its thumbnail to the rest frame's, and the
//    three thumbnails around each open window's running peak (the measured stroke frame is one of them).
// It holds the rest thumbnail, the previous one, three per window open at once, and, with keep_stroke_frames,
// one per gesture: never one per frame. The results are those of MeasureTimings on the kept trajectory and
// thumbnails (the same windows, MeasureWindow, and the same peak rules, check/stroke.h).
//
//   check::StrokeMeter meter(planned, model, {.thumbnail_factor = 4, .keep_stroke_frames = true});
//   render::Play(model, playback, render_params, source, {&meter});
//   report::TimingReport report = meter.Report(fps);
//   const image::Image* frame = meter.stroke_frame(0);  // the thumbnail nearest gesture 0's measured stroke
#pragma once

#include <memory>
#include <vector>

#include "check/measure.h"
#include "check/stroke.h"
#include "image/image.h"
#include "render/playback.h"
#include "sim/sim.h"

namespace gesture::check {

struct StrokeMeterParams {
  MeasureParams measure;
  int thumbnail_factor = 0;         // > 0: measure the frames too, downscaled by this factor
  bool keep_stroke_frames = false;  // keep the thumbnail nearest each gesture's measured frame stroke
};

class StrokeMeter : public render::PlaybackObserver {
 public:
  // Throws Error "check.stroke_joint" when a planned stroke's joint is not a joint of the model.
  StrokeMeter(std::vector<report::PlannedStroke> planned, const sim::SimModel& model, StrokeMeterParams params = {});

  void OnStep(const sim::SimState& state) override;
  void OnFrame(double t, const image::Image& frame) override;
  void OnEnd() override;

  // After OnEnd (Play calls it). Throws Error "check.window" for a window without samples (or frames).
  report::TimingReport Report(double fps) const;

  // With keep_stroke_frames and frames: the thumbnail nearest gesture i's measured frame stroke, and the time it
  // was shown; nullptr (and 0) otherwise.
  const image::Image* stroke_frame(size_t gesture) const;
  double stroke_frame_time_s(size_t gesture) const;

  // Thumbnails held now (rest frame, previous frame, window candidates, kept stroke frames).
  size_t held_thumbnails() const;
  const std::vector<double>& frame_times_s() const { return frame_times_s_; }
  const std::vector<double>& rest_difference() const { return rest_difference_; }

 private:
  using Thumbnail = std::shared_ptr<const image::Image>;
  struct SimWindow {
    StrokeWindow window;
    size_t column = 0;
    bool found = false;
    double best_t = 0.0, best_value = 0.0;
    std::vector<std::pair<double, double>> pending;  // (t, q) before the rest sample is known
  };
  struct FrameWindow {
    bool found = false, closed = false;
    size_t best = 0;
    double best_value = 0.0;
    Thumbnail before, at, after;  // frames best - 1, best, best + 1
    double stroke_s = 0.0;
    Thumbnail stroke_frame;
    double stroke_frame_t = 0.0;
  };

  void SimSample(SimWindow& w, double t, double q) const;
  void ProcessFrame(size_t index, const Thumbnail& thumbnail);
  void CloseFrameWindow(size_t gesture);

  std::vector<report::PlannedStroke> planned_;
  StrokeMeterParams params_;
  std::vector<size_t> by_begin_;  // gestures by window begin

  // Simulation.
  std::vector<SimWindow> sim_;
  std::vector<size_t> sim_open_;
  size_t sim_next_ = 0;
  long steps_ = 0;
  bool sim_reference_known_ = false;
  double previous_t_ = 0.0;
  std::vector<double> previous_q_, q_, reference_q_;

  // Frames.
  std::vector<FrameWindow> frames_;
  std::vector<size_t> frame_open_;
  size_t frame_next_ = 0;
  std::vector<double> frame_times_s_, rest_difference_;
  Thumbnail reference_, previous_;
  std::vector<std::pair<size_t, Thumbnail>> pending_;  // frames before the rest frame is known
  bool ended_ = false;
};

}  // namespace gesture::check
