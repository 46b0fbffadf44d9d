// The pixel witness of a stroke: the robot's joint positions estimated from segmentation images alone, so a
// frame-measured stroke is the stroke joint's own arrival at its extreme, not the moment the whole picture
// changes most (docs/timing-checks.md, "The two witnesses").
//
// A segmentation render (render::Renderer::RenderLabels) labels each pixel with the geom seen there. The geoms
// are grouped into the robot's rigid parts (a body with a joint and the jointless bodies fixed to it); each part
// gives three features: its first pixel moments about its centroid in the calibration render, divided by its
// area there (its centroid shift in pixels, weighted by how much of it is seen), and the square root of its area.
//
// A PixelPose is the linear model of one joint's position around one pose of the robot. Calibration renders the
// pose and each joint probed a little either way, and measures from those pixels how each feature moves per unit
// of each joint (the image Jacobian J). A frame's joint position is then the pose's plus the ridge least-squares
// solution of J dq = f - f(pose): the parts' image motion explained joint by joint, so a head roll or a base turn
// in the same clip does not move the estimate of the neck's pitch. A linear model holds near its pose only, so a
// PixelWitness keeps one about the rest pose and one about each clip's stroke pose (the clip's own keyframes at
// its stroke sync point), where the arrival at the stroke is decided.
//
// The measurement never reads the simulation state: calibration poses the robot kinematically (from the model's
// keyframe and the clips' keyframes) only to render it, and during playback only label images come in.
//
//   check::PixelWitness witness = check::CalibratePixelWitness(model, clips, [&](sim::SimState& s) {
//     return renderer.RenderLabels(s, 4);
//   });
//   const check::PixelPose& pose = witness.ForClip("joy_high");
//   double pitch = pose.Estimate(witness.parts().Measure(labels), model.JointIndex("neck_pitch"));   // rad
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "animation/library.h"
#include "image/label_image.h"
#include "sim/sim.h"

namespace gesture::check {

// Per rigid part: pixel count and the sums of the pixel centres' x and y.
struct PartMoments {
  std::vector<double> count, sum_x, sum_y;
};

// The robot's rigid parts and which of them each joint moves: the model's structure, no pose.
class PixelParts {
 public:
  explicit PixelParts(const sim::SimModel& model);
  PartMoments Measure(const image::LabelImage& labels) const;
  size_t size() const { return body_of_part_.size(); }
  bool Moves(int joint, size_t part) const { return moved_by_joint_[static_cast<size_t>(joint)][part]; }
  // Pixels of the parts joint `joint` moves (its body and everything below it).
  int MovedPixels(const PartMoments& moments, int joint) const;

 private:
  std::vector<int> part_of_label_;  // label (geom id + 1) -> part, -1 for background and world
  std::vector<int> body_of_part_;
  std::vector<std::vector<bool>> moved_by_joint_;  // joint -> part -> moved
};

struct PixelPoseParams {
  double probe_rad = 0.05;  // a hinge is probed this far each way
  double probe_m = 0.003;   // a slide this far
  // Probe each way (2 renders per joint) or only forward (1: half the calibration's cost).
  bool central_differences = true;
  int min_pixels = 4;  // a part seen by fewer pixels at the pose gives no features
  // A joint whose probe moves its parts by less than this many pixels cannot be seen from the camera at this
  // size: its stroke is reported as not visible instead of timed from noise.
  double visible_probe_px = 0.2;
  double ridge = 1e-3;  // Tikhonov weight, relative to the largest squared column norm of J
};

class PixelWitness;
struct PixelWitnessParams;

class PixelPose {
 public:
  using LabelRenderer = std::function<image::LabelImage(sim::SimState& state)>;

  // Calibrates about the pose `state` holds (the state is probed and put back). Joints `skip` says are not seen
  // (a model about another pose found so) are not probed: their columns stay zero. Throws Error
  // "check.pixel_pose" when the render shows no part of the robot or the label images change size.
  static PixelPose Calibrate(const PixelParts& parts, sim::SimState& state, const LabelRenderer& render,
                             const PixelPoseParams& params = {}, const std::vector<bool>& skip = {});

  // Joint `joint`'s position (rad or m; an index into SimModel::joints()) that best explains the moments.
  double Estimate(const PartMoments& moments, int joint) const;

  double pose_position(int joint) const { return pose_[static_cast<size_t>(joint)]; }  // in the pose calibrated about
  // How far a probe of the joint moved the parts, in pixels (the norm of its feature change), and whether that is
  // enough to time it.
  double probe_pixels(int joint) const { return probe_pixels_[static_cast<size_t>(joint)]; }
  bool visible(int joint) const { return probe_pixels(joint) >= params_.visible_probe_px; }
  // The part of the joint's pixel motion (px/rad or px/m) that no other joint's can explain (1 / the norm of the
  // joint's row of the solution): what the estimate of this joint can be read from.
  double separable_per_unit(int joint) const { return separable_per_unit_[static_cast<size_t>(joint)]; }
  // Pixels of the parts the joint moves, in the pose's render.
  int pose_moved_pixels(int joint) const { return pose_moved_pixels_[static_cast<size_t>(joint)]; }
  int width() const { return width_; }
  int height() const { return height_; }
  // Throws Error "check.pixel_pose" for a label image of another size than the calibration's.
  void CheckSize(const image::LabelImage& labels) const;
  // For a clip's model: how the stroke joint's estimate reads the top band of the stroke (PixelWitnessParams::
  // band_share): its drop from the stroke pose to the band's pose over the true drop. 1 reads it exactly; far from
  // 1 the linear model cannot place the arrival. 1 for the rest pose's model.
  double band_gain() const { return band_gain_; }

 private:
  friend PixelWitness CalibratePixelWitness(const sim::SimModel&, const std::vector<animation::ClipPtr>&,
                                            const LabelRenderer&, const PixelWitnessParams&);
  PixelPose() = default;
  std::vector<double> Features(const PartMoments& moments) const;

  PixelPoseParams params_;
  int width_ = 0, height_ = 0;
  std::vector<int> feature_of_part_;                // part -> its features' index / 3, -1 when unseen
  std::vector<double> center_x_, center_y_, area_;  // per seen part, at the pose
  std::vector<double> pose_features_;               // the features of the pose's own render
  std::vector<double> pose_;
  std::vector<double> solve_;  // joints x features, row-major: dq = solve (f - f(pose))
  std::vector<double> probe_pixels_, separable_per_unit_;
  std::vector<int> pose_moved_pixels_;
  double band_gain_ = 1.0;
};

// The rest pose's model and one per clip, about the clip's stroke pose.
class PixelWitness {
 public:
  PixelWitness(PixelParts parts, PixelPose rest, std::map<std::string, PixelPose> clips)
      : parts_(std::move(parts)), rest_(std::move(rest)), clips_(std::move(clips)) {}
  const PixelParts& parts() const { return parts_; }
  const PixelPose& rest() const { return rest_; }
  // The clip's model, or the rest pose's for a clip that was not calibrated.
  const PixelPose& ForClip(const std::string& clip) const;
  size_t clip_count() const { return clips_.size(); }

 private:
  PixelParts parts_;
  PixelPose rest_;
  std::map<std::string, PixelPose> clips_;
};

struct PixelWitnessParams {
  PixelPoseParams pose;
  double band_share = 0.3;        // the top band checked by PixelPose::band_gain
  std::string keyframe = "home";  // the rest pose (the default state when the model has no such keyframe)
};

// Calibrates about the rest pose and each clip's stroke pose (the rest pose with every track of the clip set to
// its value at the clip's stroke sync point): 2 * joints + 1 label renders for the rest pose (19 for Haru), and
// for a clip's pose 2 per joint the rest pose's model sees (PixelPose::visible; 15 for
// Haru at 160x120: an eye's roll about its own axis shows no pixel). Throws what
// PixelPose::Calibrate throws, and Error "sim.unknown_joint" for a clip track the robot does not have.
PixelWitness CalibratePixelWitness(const sim::SimModel& model, const std::vector<animation::ClipPtr>& clips,
                                   const PixelPose::LabelRenderer& render, const PixelWitnessParams& params = {});

}  // namespace gesture::check
