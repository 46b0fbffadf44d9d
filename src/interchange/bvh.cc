#include "interchange/bvh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "core/error.h"
#include "core/format.h"

namespace gesture::interchange {
namespace {

using animation::KinematicJoint;
using animation::KinematicJointKind;
using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kCentimetres = 100.0;
constexpr double kDegrees = 180.0 / M_PI;

Matrix3d RpyMatrix(const std::array<double, 3>& rpy) {
  // URDF: fixed-axis roll (x), pitch (y), yaw (z) = Rz(yaw) Ry(pitch) Rx(roll).
  return (AngleAxisd(rpy[2], Vector3d::UnitZ()) * AngleAxisd(rpy[1], Vector3d::UnitY()) *
          AngleAxisd(rpy[0], Vector3d::UnitX()))
      .toRotationMatrix();
}

// R = Rz(z) Rx(x) Ry(y) -> (z, x, y) in radians.
std::array<double, 3> ZxyAngles(const Matrix3d& r) {
  const double x = std::asin(std::clamp(r(2, 1), -1.0, 1.0));
  const double z = std::atan2(-r(0, 1), r(1, 1));
  const double y = std::atan2(-r(2, 0), r(2, 2));
  return {z, x, y};
}

Matrix3d ZxyMatrix(double z, double x, double y) {
  return (AngleAxisd(z, Vector3d::UnitZ()) * AngleAxisd(x, Vector3d::UnitX()) * AngleAxisd(y, Vector3d::UnitY()))
      .toRotationMatrix();
}

bool Movable(const KinematicJoint& j) { return j.kind != KinematicJointKind::kFixed; }

// One BVH joint: a movable URDF joint with its rest transform from the frame of its BVH parent (the child link
// of the nearest movable ancestor, or the root link), fixed joints in between folded in.
struct ExportJoint {
  int urdf = 0;     // index into kinematics.joints
  int parent = -1;  // index into the ExportJoint list
  Vector3d offset;  // m
  Matrix3d rest;    // rotation of the joint frame in the parent's frame
  Vector3d axis;
  std::vector<int> children;
};

std::vector<ExportJoint> ExportJoints(const animation::RobotKinematics& k) {
  std::vector<ExportJoint> out;
  std::vector<int> export_of(k.joints.size(), -1);
  for (size_t i = 0; i < k.joints.size(); ++i) {
    if (!Movable(k.joints[i])) continue;
    // Compose origins from the nearest movable ancestor (exclusive) down to this joint.
    Eigen::Isometry3d rest = Eigen::Isometry3d::Identity();
    int j = static_cast<int>(i);
    int parent_export = -1;
    std::vector<int> chain;
    while (j >= 0) {
      chain.push_back(j);
      const int up = k.joints[static_cast<size_t>(j)].parent_joint;
      if (up >= 0 && Movable(k.joints[static_cast<size_t>(up)])) {
        parent_export = export_of[static_cast<size_t>(up)];
        break;
      }
      j = up;
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const KinematicJoint& c = k.joints[static_cast<size_t>(*it)];
      Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
      origin.linear() = RpyMatrix(c.origin_rpy);
      origin.translation() = Vector3d(c.origin_xyz[0], c.origin_xyz[1], c.origin_xyz[2]);
      rest = rest * origin;
    }
    ExportJoint e;
    e.urdf = static_cast<int>(i);
    e.parent = parent_export;
    e.offset = rest.translation();
    e.rest = rest.linear();
    e.axis = Vector3d(k.joints[i].axis[0], k.joints[i].axis[1], k.joints[i].axis[2]).normalized();
    export_of[i] = static_cast<int>(out.size());
    if (parent_export >= 0) out[static_cast<size_t>(parent_export)].children.push_back(static_cast<int>(out.size()));
    out.push_back(e);
  }
  return out;
}

std::string Fixed(double v) { return FormatFixed(std::abs(v) < 5e-7 ? 0.0 : v, 6); }

}  // namespace

std::string MotionToBvh(const animation::RobotKinematics& kinematics, const JointMotion& motion) {
  const std::vector<ExportJoint> joints = ExportJoints(kinematics);
  std::vector<int> motion_column(joints.size(), -1);
  for (const std::string& name : motion.joint_names) {
    bool found = false;
    for (size_t e = 0; e < joints.size(); ++e) {
      if (kinematics.joints[static_cast<size_t>(joints[e].urdf)].name == name) {
        motion_column[e] = motion.JointIndex(name);
        found = true;
      }
    }
    if (!found) {
      throw Error("export.bvh", "the motion moves joint '" + name + "', which the robot's URDF does not have",
                  {.file = kinematics.source});
    }
  }
  std::ostringstream out;
  out << "HIERARCHY\nROOT " << kinematics.root_link << "\n{\n  OFFSET 0.000000 0.000000 0.000000\n"
      << "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  std::function<void(int, int)> write = [&](int e, int depth) {
    const ExportJoint& j = joints[static_cast<size_t>(e)];
    const KinematicJoint& u = kinematics.joints[static_cast<size_t>(j.urdf)];
    const std::string pad(static_cast<size_t>(depth) * 2, ' ');
    out << pad << "JOINT " << u.name << "\n" << pad << "{\n";
    out << pad << "  OFFSET " << Fixed(j.offset.x() * kCentimetres) << " " << Fixed(j.offset.y() * kCentimetres) << " "
        << Fixed(j.offset.z() * kCentimetres) << "\n";
    if (u.kind == KinematicJointKind::kPrismatic) {
      out << pad << "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    } else {
      out << pad << "  CHANNELS 3 Zrotation Xrotation Yrotation\n";
    }
    for (int c : j.children) write(c, depth + 1);
    if (j.children.empty()) {
      out << pad << "  End Site\n"
          << pad << "  {\n"
          << pad << "    OFFSET 0.000000 0.000000 2.000000\n"
          << pad << "  }\n";
    }
    out << pad << "}\n";
  };
  for (size_t e = 0; e < joints.size(); ++e) {
    if (joints[e].parent < 0) write(static_cast<int>(e), 1);
  }
  out << "}\nMOTION\nFrames: " << motion.time_s.size() << "\nFrame Time: " << Fixed(1.0 / motion.fps) << "\n";
  // Channels are written in hierarchy order, the order of `write` above.
  std::vector<int> order;
  std::function<void(int)> collect = [&](int e) {
    order.push_back(e);
    for (int c : joints[static_cast<size_t>(e)].children) collect(c);
  };
  for (size_t e = 0; e < joints.size(); ++e) {
    if (joints[e].parent < 0) collect(static_cast<int>(e));
  }
  for (size_t f = 0; f < motion.time_s.size(); ++f) {
    std::string line = "0.000000 0.000000 0.000000 0.000000 0.000000 0.000000";
    for (int e : order) {
      const ExportJoint& j = joints[static_cast<size_t>(e)];
      const KinematicJoint& u = kinematics.joints[static_cast<size_t>(j.urdf)];
      const double q = motion_column[static_cast<size_t>(e)] >= 0
                           ? motion.position[f][static_cast<size_t>(motion_column[static_cast<size_t>(e)])]
                           : 0.0;
      Matrix3d rotation = j.rest;
      if (u.kind == KinematicJointKind::kPrismatic) {
        const Vector3d p = (j.offset + j.rest * (j.axis * q)) * kCentimetres;
        for (double v : {p.x(), p.y(), p.z()}) line.append(" ").append(Fixed(v));
      } else {
        rotation = j.rest * AngleAxisd(q, j.axis).toRotationMatrix();
      }
      const auto zxy = ZxyAngles(rotation);
      for (double v : zxy) line.append(" ").append(Fixed(v * kDegrees));
    }
    out << line << "\n";
  }
  return out.str();
}

int BvhDocument::NodeIndex(const std::string& name) const {
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (!nodes[i].end_site && nodes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

BvhDocument ParseBvh(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  BvhDocument doc;
  int line_number = 0;
  std::vector<std::string> tokens;
  std::vector<int> token_lines;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    std::istringstream words(line);
    for (std::string w; words >> w;) {
      tokens.push_back(w);
      token_lines.push_back(line_number);
    }
  }
  size_t pos = 0;
  auto fail = [&](const std::string& what) -> Error {
    const int line = pos < token_lines.size() ? token_lines[pos] : line_number;
    return Error("bvh.parse", what, {.file = source, .line = line});
  };
  auto next = [&]() -> const std::string& {
    if (pos >= tokens.size()) throw fail("unexpected end of file");
    return tokens[pos++];
  };
  auto expect = [&](const std::string& word) {
    if (pos >= tokens.size() || tokens[pos] != word) {
      throw fail("expected '" + word + "', found '" + (pos < tokens.size() ? tokens[pos] : "end of file") + "'");
    }
    ++pos;
  };
  auto number = [&]() {
    const std::string& w = next();
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (end == w.c_str() || *end != '\0' || !std::isfinite(v))
      throw fail("expected a finite number, found '" + w + "'");
    return v;
  };
  expect("HIERARCHY");
  std::function<void(int, bool)> node = [&](int parent, bool end_site) {
    BvhNode n;
    n.parent = parent;
    n.end_site = end_site;
    n.name = end_site ? "End Site" : next();
    expect("{");
    expect("OFFSET");
    for (double& v : n.offset) v = number();
    if (!end_site) {
      expect("CHANNELS");
      const double count = number();
      if (count < 0 || count > 6 || count != std::floor(count)) throw fail("CHANNELS takes 0 to 6 channels");
      n.first_channel = doc.channel_count;
      for (int c = 0; c < static_cast<int>(count); ++c) n.channels.push_back(next());
      doc.channel_count += static_cast<int>(count);
    }
    doc.nodes.push_back(n);
    const int self = static_cast<int>(doc.nodes.size()) - 1;
    while (pos < tokens.size() && tokens[pos] != "}") {
      if (tokens[pos] == "JOINT") {
        ++pos;
        node(self, false);
      } else if (tokens[pos] == "End") {
        ++pos;
        expect("Site");
        node(self, true);
      } else {
        throw fail("expected JOINT, End Site or '}', found '" + tokens[pos] + "'");
      }
    }
    expect("}");
  };
  expect("ROOT");
  node(-1, false);
  expect("MOTION");
  expect("Frames:");
  const double frames = number();
  if (frames < 0 || frames != std::floor(frames)) throw fail("Frames: must be a whole number");
  expect("Frame");
  expect("Time:");
  doc.frame_time_s = number();
  if (!(doc.frame_time_s > 0.0)) throw fail("Frame Time: must be positive");
  // Sized by what the file holds, not by what it claims: every frame holds at least one value, so a count above
  // the values present is refused before any size is computed from it (1e38 frames overflowed the conversion;
  // with no channels declared, any count of empty frames matched zero values).
  const size_t values = tokens.size() - pos;
  if (frames > static_cast<double>(values) || (frames > 0 && doc.channel_count == 0)) {
    throw fail("Frames: " + FormatNumber(frames) + " frames, but MOTION holds " + std::to_string(values) +
               " values for " + std::to_string(doc.channel_count) + " channels");
  }
  if (values != static_cast<size_t>(frames) * static_cast<size_t>(doc.channel_count)) {
    std::string what = "MOTION holds ";
    what.append(std::to_string(values)).append(" values; ").append(std::to_string(static_cast<long>(frames)));
    what.append(" frames of ").append(std::to_string(doc.channel_count)).append(" channels need ");
    what.append(std::to_string(static_cast<size_t>(frames) * static_cast<size_t>(doc.channel_count)));
    throw fail(what);
  }
  for (long f = 0; f < static_cast<long>(frames); ++f) {
    std::vector<double> row(static_cast<size_t>(doc.channel_count));
    for (double& v : row) v = number();
    doc.frames.push_back(std::move(row));
  }
  return doc;
}

JointMotion JointMotionFromBvh(const animation::RobotKinematics& kinematics, const BvhDocument& bvh) {
  const std::vector<ExportJoint> joints = ExportJoints(kinematics);
  JointMotion motion;
  motion.fps = 1.0 / bvh.frame_time_s;
  for (const ExportJoint& j : joints) motion.joint_names.push_back(kinematics.joints[static_cast<size_t>(j.urdf)].name);
  for (size_t f = 0; f < bvh.frames.size(); ++f) {
    motion.time_s.push_back(static_cast<double>(f) * bvh.frame_time_s);
    std::vector<double> q(joints.size(), 0.0);
    for (size_t e = 0; e < joints.size(); ++e) {
      const ExportJoint& j = joints[e];
      const int n = bvh.NodeIndex(motion.joint_names[e]);
      if (n < 0) throw Error("bvh.parse", "no JOINT " + motion.joint_names[e]);
      const BvhNode& node = bvh.nodes[static_cast<size_t>(n)];
      const std::vector<double>& row = bvh.frames[f];
      auto channel = [&](const std::string& name) {
        for (size_t c = 0; c < node.channels.size(); ++c) {
          if (node.channels[c] == name) return row[static_cast<size_t>(node.first_channel) + c];
        }
        throw Error("bvh.parse", "JOINT " + node.name + " has no " + name + " channel");
      };
      if (kinematics.joints[static_cast<size_t>(j.urdf)].kind == KinematicJointKind::kPrismatic) {
        const Vector3d p(channel("Xposition"), channel("Yposition"), channel("Zposition"));
        q[e] = j.axis.dot(j.rest.transpose() * (p / kCentimetres - j.offset));
      } else {
        const Matrix3d r = j.rest.transpose() * ZxyMatrix(channel("Zrotation") / kDegrees,
                                                          channel("Xrotation") / kDegrees,
                                                          channel("Yrotation") / kDegrees);
        const Vector3d s(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
        q[e] = std::atan2(0.5 * s.dot(j.axis), 0.5 * (r.trace() - 1.0));
      }
    }
    motion.position.push_back(q);
    motion.velocity.emplace_back(joints.size(), 0.0);
  }
  return motion;
}

}  // namespace gesture::interchange
