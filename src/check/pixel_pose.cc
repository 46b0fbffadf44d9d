#include "check/pixel_pose.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gesture::check {

namespace {
constexpr size_t kFeaturesPerPart = 3;
}  // namespace

PixelParts::PixelParts(const sim::SimModel& model) {
  const std::vector<sim::Body>& bodies = model.bodies();
  const std::vector<sim::Joint>& joints = model.joints();
  const std::vector<int>& geom_body = model.geom_bodies();
  // Rigid parts: a body with a joint (or hanging from the world) starts one; a jointless body joins its parent's.
  std::vector<int> part_of_body(bodies.size(), -1);
  for (size_t b = 1; b < bodies.size(); ++b) {
    const int parent = bodies[b].parent;
    if (bodies[b].joint_count > 0 || parent <= 0) {
      part_of_body[b] = static_cast<int>(body_of_part_.size());
      body_of_part_.push_back(static_cast<int>(b));
    } else {
      part_of_body[b] = part_of_body[static_cast<size_t>(parent)];
    }
  }
  part_of_label_.assign(geom_body.size() + 1, -1);
  for (size_t g = 0; g < geom_body.size(); ++g) {
    if (geom_body[g] > 0) part_of_label_[g + 1] = part_of_body[static_cast<size_t>(geom_body[g])];
  }
  for (const sim::Joint& joint : joints) {
    std::vector<bool> moved(body_of_part_.size(), false);
    for (size_t p = 0; p < body_of_part_.size(); ++p) {
      for (int a = body_of_part_[p]; a > 0; a = bodies[static_cast<size_t>(a)].parent) {
        if (a == joint.body_id) moved[p] = true;
      }
    }
    moved_by_joint_.push_back(std::move(moved));
  }
}

PartMoments PixelParts::Measure(const image::LabelImage& labels) const {
  PartMoments m{std::vector<double>(size(), 0.0), std::vector<double>(size(), 0.0), std::vector<double>(size(), 0.0)};
  for (int y = 0; y < labels.height; ++y) {
    const uint16_t* row = labels.labels.data() + static_cast<size_t>(y) * static_cast<size_t>(labels.width);
    for (int x = 0; x < labels.width; ++x) {
      const uint16_t label = row[x];
      if (label >= part_of_label_.size() || part_of_label_[label] < 0) continue;
      const auto part = static_cast<size_t>(part_of_label_[label]);
      m.count[part] += 1.0;
      m.sum_x[part] += x + 0.5;
      m.sum_y[part] += y + 0.5;
    }
  }
  return m;
}

int PixelParts::MovedPixels(const PartMoments& moments, int joint) const {
  double count = 0.0;
  for (size_t p = 0; p < size(); ++p) count += Moves(joint, p) ? moments.count[p] : 0.0;
  return static_cast<int>(count);
}

void PixelPose::CheckSize(const image::LabelImage& labels) const {
  if (labels.width != width_ || labels.height != height_) {
    throw Error("check.pixel_pose", "a " + std::to_string(labels.width) + "x" + std::to_string(labels.height) +
                                        " label image against a calibration at " + std::to_string(width_) + "x" +
                                        std::to_string(height_));
  }
}

PixelPose PixelPose::Calibrate(const PixelParts& parts, sim::SimState& state, const LabelRenderer& render,
                               const PixelPoseParams& params, const std::vector<bool>& skip) {
  PixelPose pose;
  pose.params_ = params;
  const std::vector<sim::Joint>& joints = state.model().joints();
  for (const sim::Joint& joint : joints) pose.pose_.push_back(state.JointPosition(joint.name));
  const image::LabelImage center = render(state);
  pose.width_ = center.width;
  pose.height_ = center.height;
  const PartMoments m = parts.Measure(center);
  pose.feature_of_part_.assign(parts.size(), -1);
  int seen = 0;
  for (size_t p = 0; p < parts.size(); ++p) {
    if (m.count[p] < params.min_pixels) continue;
    pose.feature_of_part_[p] = seen++;
    pose.center_x_.push_back(m.sum_x[p] / m.count[p]);
    pose.center_y_.push_back(m.sum_y[p] / m.count[p]);
    pose.area_.push_back(m.count[p]);
  }
  if (seen == 0) {
    throw Error("check.pixel_pose", "the segmentation render shows no part of the robot (" +
                                        std::to_string(center.width) + "x" + std::to_string(center.height) + ")");
  }
  pose.pose_features_ = pose.Features(m);
  for (size_t j = 0; j < joints.size(); ++j)
    pose.pose_moved_pixels_.push_back(parts.MovedPixels(m, static_cast<int>(j)));

  // The image Jacobian by finite differences about the pose.
  auto features_of = [&](const image::LabelImage& labels) {
    pose.CheckSize(labels);
    return pose.Features(parts.Measure(labels));
  };
  const auto features = static_cast<Eigen::Index>(pose.pose_features_.size());
  const auto n = static_cast<Eigen::Index>(joints.size());
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(features, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (static_cast<size_t>(j) < skip.size() && skip[static_cast<size_t>(j)]) continue;
    const sim::Joint& joint = joints[static_cast<size_t>(j)];
    const double q0 = pose.pose_[static_cast<size_t>(j)];
    const double probe = joint.type == sim::JointType::kRevolute ? params.probe_rad : params.probe_m;
    state.SetJointPosition(joint.name, q0 + probe);
    const double q_plus = state.JointPosition(joint.name);
    const std::vector<double> plus = features_of(render(state));
    double q_minus = q0;
    std::vector<double> minus = pose.pose_features_;
    if (params.central_differences) {
      state.SetJointPosition(joint.name, q0 - probe);
      q_minus = state.JointPosition(joint.name);
      minus = features_of(render(state));
    }
    state.SetJointPosition(joint.name, q0);
    if (!(q_plus - q_minus > 0.0)) continue;  // a joint with no range cannot be probed
    for (Eigen::Index f = 0; f < features; ++f) {
      jacobian(f, j) = (plus[static_cast<size_t>(f)] - minus[static_cast<size_t>(f)]) / (q_plus - q_minus);
    }
  }
  double largest = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double norm = jacobian.col(j).norm();
    const sim::Joint& joint = joints[static_cast<size_t>(j)];
    pose.probe_pixels_.push_back(norm * (joint.type == sim::JointType::kRevolute ? params.probe_rad : params.probe_m));
    largest = std::max(largest, norm * norm);
  }
  // Ridge least squares: a joint the camera cannot see stays at the pose instead of absorbing the others' motion.
  const Eigen::MatrixXd normal = jacobian.transpose() * jacobian +
                                 params.ridge * std::max(largest, 1e-12) * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd solve = normal.ldlt().solve(jacobian.transpose());
  pose.solve_.resize(static_cast<size_t>(n * features));
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index f = 0; f < features; ++f) pose.solve_[static_cast<size_t>(j * features + f)] = solve(j, f);
    // A unit of feature noise moves the estimate by at most the row's norm: its inverse is the motion, in
    // pixels per unit of the joint, that the other joints cannot explain away.
    const double row = solve.row(j).norm();
    pose.separable_per_unit_.push_back(row > 0.0 ? 1.0 / row : 0.0);
  }
  return pose;
}

std::vector<double> PixelPose::Features(const PartMoments& m) const {
  std::vector<double> f(kFeaturesPerPart * area_.size(), 0.0);
  for (size_t p = 0; p < feature_of_part_.size(); ++p) {
    const int i = feature_of_part_[p];
    if (i < 0) continue;
    const auto k = static_cast<size_t>(i);
    // First moments about the pose's centroid over the pose's area: a centroid shift in pixels, continuous as
    // the part is hidden and shown.
    const double n = m.count[p];
    f[kFeaturesPerPart * k] = (m.sum_x[p] - n * center_x_[k]) / area_[k];
    f[kFeaturesPerPart * k + 1] = (m.sum_y[p] - n * center_y_[k]) / area_[k];
    f[kFeaturesPerPart * k + 2] = std::sqrt(n);
  }
  return f;
}

double PixelPose::Estimate(const PartMoments& moments, int joint) const {
  const std::vector<double> f = Features(moments);
  const size_t count = f.size(), j = static_cast<size_t>(joint);
  double q = pose_[j];
  for (size_t i = 0; i < count; ++i) q += solve_[j * count + i] * (f[i] - pose_features_[i]);
  return q;
}

const PixelPose& PixelWitness::ForClip(const std::string& clip) const {
  const auto it = clips_.find(clip);
  return it == clips_.end() ? rest_ : it->second;
}

PixelWitness CalibratePixelWitness(const sim::SimModel& model, const std::vector<animation::ClipPtr>& clips,
                                   const PixelPose::LabelRenderer& render, const PixelWitnessParams& params) {
  PixelParts parts(model);
  sim::SimState state(model);
  auto reset = [&] {
    if (params.keyframe.empty()) return;
    try {
      state.ResetToKeyframe(params.keyframe);
    } catch (const Error&) {  // a robot without the keyframe is calibrated about its default pose
    }
  };
  reset();
  PixelPose rest = PixelPose::Calibrate(parts, state, render, params.pose);
  std::vector<bool> unseen;
  for (size_t j = 0; j < model.joints().size(); ++j) {
    unseen.push_back(!rest.visible(static_cast<int>(j)));
  }
  std::map<std::string, PixelPose> by_clip;
  for (const animation::ClipPtr& clip : clips) {
    if (by_clip.count(clip->name()) > 0) continue;
    reset();
    const animation::ClipSample sample = clip->Sample(clip->sync().stroke);
    for (size_t i = 0; i < clip->tracks().size(); ++i) {
      state.SetJointPosition(clip->tracks()[i].joint, sample.values[i]);
    }
    PixelPose pose = PixelPose::Calibrate(parts, state, render, params.pose, unseen);
    // Can the model read the top of this clip's stroke, where the arrival is decided? The pose a band below the
    // stroke (every track moved back toward rest by band_share of its way there) must read as that much lower.
    const int stroke = model.JointIndex(clip->stroke_joint());
    const double stroke_q = pose.pose_position(stroke);
    reset();
    const double rest_q = state.JointPosition(clip->stroke_joint());
    for (size_t i = 0; i < clip->tracks().size(); ++i) {
      const double home = state.JointPosition(clip->tracks()[i].joint);
      state.SetJointPosition(clip->tracks()[i].joint, home + (1.0 - params.band_share) * (sample.values[i] - home));
    }
    const double band_q = state.JointPosition(clip->stroke_joint());
    if (std::abs(stroke_q - band_q) > 1e-9 && std::abs(stroke_q - rest_q) > 1e-9) {
      pose.band_gain_ = (stroke_q - pose.Estimate(parts.Measure(render(state)), stroke)) / (stroke_q - band_q);
    }
    by_clip.emplace(clip->name(), std::move(pose));
  }
  return PixelWitness(std::move(parts), std::move(rest), std::move(by_clip));
}

}  // namespace gesture::check
