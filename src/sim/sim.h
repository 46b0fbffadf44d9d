// Module sim: the robot in MuJoCo: SimModel/SimState, the throwing error handler, trajectories, pose sequences.
// The robot in MuJoCo: an immutable SimModel (mjModel plus joint/actuator lookup tables) and a mutable SimState
// (mjData) that is stepped at a fixed timestep with position targets set by joint name.
//
//   gesture::sim::SimModel model = gesture::sim::SimModel::Load("robots/haru/scene.xml");
//   gesture::sim::SimState state(model);
//   state.ResetToKeyframe("home");
//   state.SetTarget("neck_pitch", 0.3);
//   state.StepFor(0.5);                       // whole timesteps
//   double q = state.JointPosition("neck_pitch");
//   state.ThrowIfWarnings();                  // any MuJoCo warning (bad qacc, ...) becomes an Error
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

struct mjModel_;
struct mjData_;
typedef struct mjModel_ mjModel;
typedef struct mjData_ mjData;

namespace gesture::sim {

enum class JointType { kRevolute, kPrismatic };

// One actuated 1-dof joint of the robot.
struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  int joint_id = -1;
  int qpos_address = -1;
  int dof_address = -1;
  int actuator_id = -1;  // position actuator driving it, -1 if none
  int body_id = -1;      // the body it moves (an index into SimModel::bodies())
  double lower = 0.0;    // joint range (rad or m)
  double upper = 0.0;
  double axis[3] = {0, 0, 0};  // in the parent body frame
};

// One body of the kinematic tree, in MuJoCo's order (a parent comes before its children).
struct Body {
  std::string name;
  int parent = -1;      // -1 for the world (bodies()[0])
  int joint_count = 0;  // joints of any type that move it relative to its parent
};

class SimModel {
 public:
  // Loads an MJCF (or URDF) file. Throws Error "sim.load" with MuJoCo's message (it names the line).
  static SimModel Load(const std::string& path);

  const mjModel* get() const { return model_.get(); }
  const std::string& path() const { return path_; }
  double timestep() const;

  // The hinge and slide joints, in model order.
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<Body>& bodies() const { return bodies_; }
  // The body of each geom (indexed by geom id).
  const std::vector<int>& geom_bodies() const { return geom_bodies_; }
  // Index into joints(); throws Error "sim.unknown_joint" listing the valid names.
  int JointIndex(std::string_view name) const;
  const Joint& joint(std::string_view name) const { return joints_[static_cast<size_t>(JointIndex(name))]; }

  // Geom id by name, -1 when absent.
  int GeomId(std::string_view name) const;

 private:
  struct ModelDeleter {
    void operator()(mjModel* m) const;
  };
  SimModel(std::unique_ptr<mjModel, ModelDeleter> model, std::string path);

  std::shared_ptr<mjModel> model_;  // shared so SimModel copies stay cheap and immutable
  std::string path_;
  std::vector<Joint> joints_;
  std::vector<Body> bodies_;
  std::vector<int> geom_bodies_;
};

class SimState {
 public:
  explicit SimState(const SimModel& model);
  SimState(const SimState&) = delete;
  SimState& operator=(const SimState&) = delete;
  SimState(SimState&&) noexcept = default;
  SimState& operator=(SimState&&) noexcept = default;

  const SimModel& model() const { return model_; }
  mjData* data() { return data_.get(); }
  const mjData* data() const { return data_.get(); }

  // Resets qpos/ctrl to the named keyframe (throws "sim.unknown_keyframe") and computes forward kinematics.
  void ResetToKeyframe(std::string_view name);

  // Position target of a joint's actuator, clamped to the joint range. Throws "sim.no_actuator".
  void SetTarget(std::string_view joint_name, double target);
  void SetTargetByIndex(int joint_index, double target);

  // Places a joint kinematically (clamped to its range) and its target with it, then recomputes kinematics:
  // for posing snapshots, not for motion (use SetTarget and Step for that).
  void SetJointPosition(std::string_view joint_name, double value);

  // One mj_step; StepFor runs round(seconds / timestep) steps.
  void Step();
  void StepFor(double seconds);

  double time() const;
  double JointPosition(std::string_view joint_name) const;
  double JointVelocity(std::string_view joint_name) const;
  double JointPositionByIndex(int joint_index) const;
  double JointVelocityByIndex(int joint_index) const;

  // MuJoCo warnings raised so far (from mjData's warning counters and the warning handler).
  std::vector<std::string> Warnings() const;
  // Throws Error "sim.warning" listing them when there is any.
  void ThrowIfWarnings() const;

 private:
  struct DataDeleter {
    void operator()(mjData* d) const;
  };
  SimModel model_;  // a cheap shared copy: the state keeps its model alive
  std::unique_ptr<mjData, DataDeleter> data_;
  mutable std::vector<std::string> handler_warnings_;
};

// Joint positions and velocities sampled at every recorded step, for stroke measurement and plots.
struct Trajectory {
  std::vector<std::string> joint_names;
  std::vector<double> time_s;
  std::vector<std::vector<double>> position;  // [sample][joint]
  std::vector<std::vector<double>> velocity;  // [sample][joint]

  void Record(const SimState& state);
  int JointColumn(std::string_view name) const;  // -1 when absent
  // CSV: time_s,<joint>_pos...,<joint>_vel... (documented in docs/timing-checks.md)
  std::string ToCsv() const;
};

// ToCsv one piece at a time, for writers that stream the trajectory to a file as the simulation runs: the header
// line, then one line per sample (q and v hold one value per joint, in joint_names order).
std::string TrajectoryCsvHeader(const std::vector<std::string>& joint_names);
void AppendTrajectoryCsvRow(std::string& out, double time_s, const std::vector<double>& q,
                            const std::vector<double>& v);

}  // namespace gesture::sim
