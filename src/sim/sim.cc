#include "sim/sim.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/format.h"
#include "sim/mujoco_error.h"

namespace gesture::sim {

void SimModel::ModelDeleter::operator()(mjModel* m) const { mj_deleteModel(m); }
void SimState::DataDeleter::operator()(mjData* d) const { mj_deleteData(d); }

SimModel SimModel::Load(const std::string& path) {
  InstallMujocoHandlers();
  char error[1000] = "";
  mjModel* raw = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (raw == nullptr) {
    throw Error("sim.load", std::string("MuJoCo could not load the model: ") + error, {.file = path});
  }
  // Load-time warnings (e.g. from the compiler) are reported through the handler; surface them as errors too.
  std::vector<std::string> warnings = TakeMujocoWarnings();
  std::string load_warning = error;
  if (!load_warning.empty()) warnings.push_back(load_warning);
  if (!warnings.empty()) {
    mj_deleteModel(raw);
    throw Error("sim.load", "MuJoCo warned while loading: " + warnings.front(), {.file = path});
  }
  return SimModel(std::unique_ptr<mjModel, ModelDeleter>(raw), path);
}

SimModel::SimModel(std::unique_ptr<mjModel, ModelDeleter> model, std::string path)
    : model_(model.release(), ModelDeleter{}), path_(std::move(path)) {
  const mjModel* m = model_.get();
  for (int j = 0; j < m->njnt; ++j) {
    const int type = m->jnt_type[j];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE) continue;
    Joint joint;
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    joint.name = name != nullptr ? name : "joint" + std::to_string(j);
    joint.type = type == mjJNT_HINGE ? JointType::kRevolute : JointType::kPrismatic;
    joint.joint_id = j;
    joint.qpos_address = m->jnt_qposadr[j];
    joint.dof_address = m->jnt_dofadr[j];
    joint.body_id = m->jnt_bodyid[j];
    joint.lower = m->jnt_range[2 * j];
    joint.upper = m->jnt_range[2 * j + 1];
    for (int k = 0; k < 3; ++k) joint.axis[k] = m->jnt_axis[3 * j + k];
    for (int a = 0; a < m->nu; ++a) {
      if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == j) joint.actuator_id = a;
    }
    joints_.push_back(std::move(joint));
  }
  for (int b = 0; b < m->nbody; ++b) {
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    bodies_.push_back({.name = name != nullptr ? name : "body" + std::to_string(b),
                       .parent = b == 0 ? -1 : m->body_parentid[b],
                       .joint_count = m->body_jntnum[b]});
  }
  geom_bodies_.assign(m->geom_bodyid, m->geom_bodyid + m->ngeom);
}

double SimModel::timestep() const { return model_->opt.timestep; }

int SimModel::JointIndex(std::string_view name) const {
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int>(i);
  }
  std::string valid;
  for (const auto& j : joints_) valid += (valid.empty() ? "" : ", ") + j.name;
  throw Error("sim.unknown_joint", "unknown joint '" + std::string(name) + "'; the model has: " + valid,
              {.file = path_});
}

int SimModel::GeomId(std::string_view name) const {
  return mj_name2id(model_.get(), mjOBJ_GEOM, std::string(name).c_str());
}

SimState::SimState(const SimModel& model) : model_(model), data_(mj_makeData(model.get())) {
  if (!data_) throw Error("sim.alloc", "mj_makeData failed", {.file = model.path()});
  mj_forward(model_.get(), data_.get());
}

void SimState::ResetToKeyframe(std::string_view name) {
  const mjModel* m = model_.get();
  const int key = mj_name2id(m, mjOBJ_KEY, std::string(name).c_str());
  if (key < 0) {
    throw Error("sim.unknown_keyframe", "the model has no keyframe named '" + std::string(name) + "'",
                {.file = model_.path()});
  }
  mj_resetDataKeyframe(m, data_.get(), key);
  // Position actuators hold the keyframe pose: targets start at the keyframe's joint positions.
  for (const Joint& joint : model_.joints()) {
    if (joint.actuator_id >= 0) data_->ctrl[joint.actuator_id] = data_->qpos[joint.qpos_address];
  }
  mj_forward(m, data_.get());
}

void SimState::SetTargetByIndex(int joint_index, double target) {
  const Joint& joint = model_.joints().at(static_cast<size_t>(joint_index));
  if (joint.actuator_id < 0) {
    throw Error("sim.no_actuator", "joint '" + joint.name + "' has no position actuator", {.file = model_.path()});
  }
  data_->ctrl[joint.actuator_id] = std::clamp(target, joint.lower, joint.upper);
}

void SimState::SetTarget(std::string_view joint_name, double target) {
  SetTargetByIndex(model_.JointIndex(joint_name), target);
}

void SimState::SetJointPosition(std::string_view joint_name, double value) {
  const Joint& joint = model_.joint(joint_name);
  const double clamped = std::clamp(value, joint.lower, joint.upper);
  data_->qpos[joint.qpos_address] = clamped;
  data_->qvel[joint.dof_address] = 0.0;
  if (joint.actuator_id >= 0) data_->ctrl[joint.actuator_id] = clamped;
  mj_forward(model_.get(), data_.get());
}

void SimState::Step() {
  mj_step(model_.get(), data_.get());
  for (auto& w : TakeMujocoWarnings()) handler_warnings_.push_back(std::move(w));
}

void SimState::StepFor(double seconds) {
  const long steps = std::lround(seconds / model_.timestep());
  for (long i = 0; i < steps; ++i) Step();
}

double SimState::time() const { return data_->time; }

double SimState::JointPositionByIndex(int joint_index) const {
  return data_->qpos[model_.joints().at(static_cast<size_t>(joint_index)).qpos_address];
}
double SimState::JointVelocityByIndex(int joint_index) const {
  return data_->qvel[model_.joints().at(static_cast<size_t>(joint_index)).dof_address];
}
double SimState::JointPosition(std::string_view joint_name) const {
  return JointPositionByIndex(model_.JointIndex(joint_name));
}
double SimState::JointVelocity(std::string_view joint_name) const {
  return JointVelocityByIndex(model_.JointIndex(joint_name));
}

std::vector<std::string> SimState::Warnings() const {
  static const char* kNames[mjNWARNING] = {"near-singular inertia",
                                           "contact list full",
                                           "constraint list full",
                                           "visual geom list full",
                                           "bad qpos",
                                           "bad qvel",
                                           "bad qacc",
                                           "bad ctrl"};
  std::vector<std::string> out = handler_warnings_;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (data_->warning[i].number > 0) {
      out.push_back(std::string(kNames[i]) + " (" + std::to_string(data_->warning[i].number) + " times, last info " +
                    std::to_string(data_->warning[i].lastinfo) + ")");
    }
  }
  return out;
}

void SimState::ThrowIfWarnings() const {
  const auto warnings = Warnings();
  if (warnings.empty()) return;
  std::string joined;
  for (const auto& w : warnings) joined += (joined.empty() ? "" : "; ") + w;
  throw Error("sim.warning", "MuJoCo warnings at t=" + std::to_string(time()) + " s: " + joined,
              {.file = model_.path()});
}

void Trajectory::Record(const SimState& state) {
  const auto& joints = state.model().joints();
  if (joint_names.empty()) {
    for (const auto& j : joints) joint_names.push_back(j.name);
  }
  time_s.push_back(state.time());
  std::vector<double> q(joints.size()), v(joints.size());
  for (size_t i = 0; i < joints.size(); ++i) {
    q[i] = state.JointPositionByIndex(static_cast<int>(i));
    v[i] = state.JointVelocityByIndex(static_cast<int>(i));
  }
  position.push_back(std::move(q));
  velocity.push_back(std::move(v));
}

int Trajectory::JointColumn(std::string_view name) const {
  for (size_t i = 0; i < joint_names.size(); ++i) {
    if (joint_names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::string TrajectoryCsvHeader(const std::vector<std::string>& joint_names) {
  std::string out = "time_s";
  for (const auto& n : joint_names) out.append(",").append(n).append("_pos");
  for (const auto& n : joint_names) out.append(",").append(n).append("_vel");
  out += "\n";
  return out;
}

void AppendTrajectoryCsvRow(std::string& out, double time_s, const std::vector<double>& q,
                            const std::vector<double>& v) {
  out += FormatFixed(time_s, 4);
  for (double x : q) out.append(",").append(FormatFixed(x, 6));
  for (double x : v) out.append(",").append(FormatFixed(x, 6));
  out += "\n";
}

std::string Trajectory::ToCsv() const {
  std::string out = TrajectoryCsvHeader(joint_names);
  for (size_t s = 0; s < time_s.size(); ++s) AppendTrajectoryCsvRow(out, time_s[s], position[s], velocity[s]);
  return out;
}

}  // namespace gesture::sim
