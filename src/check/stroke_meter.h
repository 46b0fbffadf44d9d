// The stroke measurement of MeasureTimings, done while the playback runs, so a long render keeps neither its
// trajectory nor its frames for it (docs/rendering.md, "Memory"). A render::PlaybackObserver that keeps
//  - of the simulation: the stroke joint's samples inside each gesture's window (a window is at most
//    search_before_ms + search_after_ms long, 275 samples at Haru's 2 ms step);
//  - of the frames (with a PixelWitness): per frame, the stroke joints' displacements estimated from the frame's
//    label image (check/pixel_pose.h), a few numbers; with keep_stroke_frames, the thumbnails of the frames an
//    open (or the next) window may pick as its stroke frame, and the one each gesture picked.
// It holds thumbnails for the span of the windows open at once and one per gesture: never one per frame.
// A frame stroke is the stroke instant of the stroke joint's pixel estimate in the gesture's window (the same
// window and rule as the simulation's, check/stroke.h); where the frames cannot time it, the gesture's frame
// stroke is null with a reason (report::kFrameReason*).
//
//   auto witness = std::make_shared<check::PixelWitness>(check::CalibratePixelWitness(model, clips, render_labels));
//   check::StrokeMeter meter(planned, model, {.pixel_witness = witness, .thumbnail_factor = 4,
//                                             .keep_stroke_frames = true});
//   render::Play(model, {... .label_factor = 4}, render_params, source, {&meter});
//   report::TimingReport report = meter.Report(fps);
//   const image::Image* frame = meter.stroke_frame(0);  // the thumbnail nearest gesture 0's measured stroke
#pragma once

#include <deque>
#include <memory>
#include <vector>

#include "check/measure.h"
#include "check/pixel_pose.h"
#include "check/stroke.h"
#include "image/image.h"
#include "render/playback.h"
#include "sim/sim.h"

namespace gesture::check {

struct StrokeMeterParams {
  MeasureParams measure;
  // Set: the frames are measured too, from the label images the playback renders (PlaybackParams::label_factor,
  // the calibration's size); each gesture through its clip's PixelPose.
  std::shared_ptr<const PixelWitness> pixel_witness;
  int thumbnail_factor = 1;         // the kept stroke frames are the frames downscaled by this factor
  bool keep_stroke_frames = false;  // keep the thumbnail nearest each gesture's measured frame stroke
  // In a frame of the window, fewer of the stroke joint's pixels than this share of those at its clip's stroke
  // pose: "occluded".
  double min_visible_share = 0.25;
  // The arrival is decided within the top StrokeWindow::top_share of the stroke's excursion; when that band moves
  // the stroke joint's parts by less than this many pixels (PixelPose::separable_per_unit), the pixels cannot
  // place it within a frame: "below_resolution".
  double min_arrival_px = 0.3;
  // A clip whose calibration reads the top band of its stroke wrong by more than this share (PixelPose::band_gain)
  // cannot be timed from the pixels either: "below_resolution".
  double max_band_error = 0.5;
};

class StrokeMeter : public render::PlaybackObserver {
 public:
  // Throws Error "check.stroke_joint" when a planned stroke's joint is not a joint of the model.
  StrokeMeter(std::vector<report::PlannedStroke> planned, const sim::SimModel& model, StrokeMeterParams params = {});

  void OnStep(const sim::SimState& state) override;
  // The frames it measures: the rest frame (and those before it), those in a window and within 50 ms before one.
  bool WantsLabels(double t) const override;
  void OnLabels(double t, const image::LabelImage& labels) override;
  void OnFrame(double t, const image::Image& frame) override;
  void OnEnd() override;

  // After OnEnd (Play calls it). Throws Error "check.window" for a window without samples (or frames).
  report::TimingReport Report(double fps) const;

  // With keep_stroke_frames and frames: the thumbnail nearest gesture i's measured frame stroke, and the time it
  // was shown; nullptr (and 0) otherwise.
  const image::Image* stroke_frame(size_t gesture) const;
  double stroke_frame_time_s(size_t gesture) const;

  // Thumbnails held now (frames a window may still pick, kept stroke frames).
  size_t held_thumbnails() const;
  const std::vector<double>& frame_times_s() const { return frame_times_s_; }
  // Per measured frame: gesture i's stroke joint position as the pixels show it (rad or m).
  const std::vector<double>& frame_estimate(size_t gesture) const { return estimate_[slot_of_gesture_[gesture]]; }

 private:
  using Thumbnail = std::shared_ptr<const image::Image>;
  struct SimWindow {
    StrokeWindow window;
    size_t column = 0;
    std::vector<double> times, q;  // the stroke joint in the window, and the sample before it
  };
  struct FrameWindow {
    bool found = false, closed = false;
    size_t best = 0;
    double best_value = 0.0;
    FrameStroke stroke;
    Thumbnail stroke_frame;
    double stroke_frame_t = 0.0;
  };

  double SimStroke(const SimWindow& w) const;
  void SetFrameReference(size_t index);
  double FrameValue(size_t gesture, size_t index) const;
  bool HiddenInWindow(size_t gesture) const;
  void ProcessFrame(size_t index, const Thumbnail& thumbnail);
  void CloseFrameWindow(size_t gesture);

  std::vector<report::PlannedStroke> planned_;
  StrokeMeterParams params_;
  std::vector<size_t> by_begin_;             // gestures by window begin
  std::vector<double> latest_end_by_begin_;  // the latest window end among by_begin_[0..i]

  // Simulation.
  std::vector<SimWindow> sim_;
  std::vector<size_t> sim_open_;
  size_t sim_next_ = 0;
  long steps_ = 0;
  bool sim_reference_known_ = false;
  double previous_t_ = 0.0;
  std::vector<double> previous_q_, q_, reference_q_;

  // Frames.
  struct Slot {  // a distinct (clip, stroke joint)
    const PixelPose* pose = nullptr;
    int joint = 0;           // an index into SimModel::joints()
    double reference = 0.0;  // the joint's position in the rest frame, as the rest pose's model reads it
  };
  std::vector<Slot> slots_;
  std::vector<size_t> slot_of_gesture_;  // gesture -> slot
  std::vector<FrameWindow> frames_;
  std::vector<size_t> frame_open_;
  size_t frame_next_ = 0;
  std::vector<double> frame_times_s_;
  std::vector<PartMoments> moments_;            // per frame, kept only until the frame is processed
  std::vector<std::vector<double>> estimate_;   // slot -> per frame
  std::vector<std::vector<int>> moved_pixels_;  // slot -> per frame
  bool frame_reference_known_ = false;
  bool labels_waiting_ = false;                        // OnLabels came, its OnFrame not yet
  std::deque<std::pair<size_t, Thumbnail>> recent_;    // the frames a window may still pick as its stroke frame
  std::vector<std::pair<size_t, Thumbnail>> pending_;  // frames before the rest frame is known
  bool ended_ = false;
};

}  // namespace gesture::check
