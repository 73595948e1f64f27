#include "services/sim/cell.h"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "services/sim/contact.h"

namespace seek::sim {

namespace {
constexpr int kJoints = 6;  // x, y, z, rz, rx, ry
constexpr double kStribeckLever =
    0.05;  // m: the angular Stribeck velocity is the linear one / this

// Static friction at rest falling to sliding friction over the Stribeck velocity; `ratio` is
// the speed over that velocity.
double stribeck(double sliding, double breakaway, double ratio) {
  return sliding + (breakaway - sliding) * std::exp(-ratio * ratio);
}
}  // namespace

SimulationCell::SimulationCell(const Scene& scene) : scene_(scene) {
  contact::install_contact();
  // Load from memory through MuJoCo's virtual file system: no file on disk.
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* name = "scene.xml";
  if (mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(scene.mjcf.size())) != 0) {
    throw std::runtime_error("MuJoCo VFS refused the scene");
  }
  std::memcpy(vfs.filedata[mj_findFileVFS(&vfs, name)], scene.mjcf.data(), scene.mjcf.size());
  char error[1024] = "";
  model_ = mj_loadXML(name, &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (!model_) throw std::runtime_error(std::string("MuJoCo could not load the scene: ") + error);
  data_ = mj_makeData(model_);
  tool_body_ = mj_name2id(model_, mjOBJ_BODY, "tool");
  if (tool_body_ < 0 || model_->nq != kJoints || model_->nv != kJoints) {
    throw std::runtime_error("scene has no six-joint tool body");
  }
  scene_mass_ = model_->body_mass[tool_body_];
  inertia_z_ = model_->body_inertia[3 * tool_body_ + 2];
  inertia_tilt_ = model_->body_inertia[3 * tool_body_];
  reset(scene.home);
}

SimulationCell::~SimulationCell() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void SimulationCell::reset(const ToolVector& pose, const Eigen::Vector2d& tilt) {
  for (int i = 0; i < kJoints; ++i) {
    data_->qpos[i] = i < 4 ? pose[i] : tilt[i - 4];
    data_->qvel[i] = 0;
    data_->qfrc_applied[i] = 0;
  }
  mj_forward(model_, data_);
}

double SimulationCell::timestep() const { return model_->opt.timestep; }

void SimulationCell::update_friction() {
  // The Stribeck curve as the friction constraint's bound: the constraint can only ever
  // dissipate, so a falling friction cannot feed an oscillation.
  const ToolParameters& tool = scene_.tool;
  // Translation: one friction on the tool's velocity as a whole. Each axis' bound is the
  // Stribeck force times that axis' share of the direction of motion, so a sliding tool meets
  // friction F v/|v| (a cone: an axis that does not move meets none, and a small sideways
  // correction only the spring and damping). At rest every joint of the arm sticks: each axis
  // holds up to the static friction (the share blends to 1 below `rest_velocity`).
  const Eigen::Vector3d v(data_->qvel[0], data_->qvel[1], data_->qvel[2]);
  const double speed = v.norm();
  const double magnitude =
      stribeck(tool.sliding_friction, tool.static_friction, speed / tool.stribeck_velocity);
  const double moving = speed * speed / (speed * speed + tool.rest_velocity * tool.rest_velocity);
  for (int axis = 0; axis < 3; ++axis) {
    const double share = speed > 0 ? std::abs(v[axis]) / speed : 0.0;
    model_->dof_frictionloss[axis] = magnitude * (moving * share + (1 - moving));
  }
  // Rotation: each axis its own (the wrist's joints turn one at a time here).
  for (int joint = 3; joint < kJoints; ++joint) {
    const double w = data_->qvel[joint] / (tool.stribeck_velocity / kStribeckLever);
    model_->dof_frictionloss[joint] =
        stribeck(tool.sliding_friction_rz, tool.static_friction_rz, w);
  }
}

void SimulationCell::apply(const ToolVector& force, const Eigen::Vector2d& tilt_torque) {
  for (int i = 0; i < kJoints; ++i) data_->qfrc_applied[i] = i < 4 ? force[i] : tilt_torque[i - 4];
}

void SimulationCell::step(const ImpedanceTarget& target, double duration) {
  const int steps = std::max(1, static_cast<int>(std::lround(duration / model_->opt.timestep)));
  const ToolVector mass(scene_mass_, scene_mass_, scene_mass_, inertia_z_);
  for (int s = 0; s < steps; ++s) {
    update_friction();
    mj_step1(model_, data_);
    ToolVector force;
    for (int i = 0; i < 4; ++i) {
      double error = target.setpoint[i] - data_->qpos[i];
      if (i == 3) error = std::remainder(error, 2 * std::numbers::pi);
      const double damping =
          2 * target.damping_ratio[i] * std::sqrt(std::max(target.stiffness[i], 0.0) * mass[i]);
      force[i] = target.stiffness[i] * error - damping * data_->qvel[i] + target.added_wrench[i];
    }
    Eigen::Vector2d tilt_torque;
    const double tilt_damping = 2 * target.tilt_damping_ratio *
                                std::sqrt(std::max(target.tilt_stiffness, 0.0) * inertia_tilt_);
    for (int i = 0; i < 2; ++i) {
      tilt_torque[i] = target.tilt_stiffness * (target.tilt_setpoint[i] - data_->qpos[4 + i]) -
                       tilt_damping * data_->qvel[4 + i];
    }
    apply(force, tilt_torque);
    mj_step2(model_, data_);
  }
}

void SimulationCell::rest(double duration) {
  const int steps = std::max(1, static_cast<int>(std::lround(duration / model_->opt.timestep)));
  // Stopped once, at the first period of rest; after that the state, and so everything
  // mj_forward would compute from it, stays as it is.
  bool moving = false;
  for (int i = 0; i < kJoints; ++i) moving = moving || data_->qvel[i] != 0;
  if (moving) {
    for (int i = 0; i < kJoints; ++i) data_->qvel[i] = 0;
    mj_forward(model_, data_);
  }
  data_->time += steps * model_->opt.timestep;
}

void SimulationCell::step_with_force(const ToolVector& force, double duration,
                                     double tilt_stiffness) {
  const int steps = std::max(1, static_cast<int>(std::lround(duration / model_->opt.timestep)));
  const double tilt_damping = 2 * 0.7 * std::sqrt(tilt_stiffness * inertia_tilt_);
  for (int s = 0; s < steps; ++s) {
    update_friction();
    mj_step1(model_, data_);
    Eigen::Vector2d tilt_torque;
    for (int i = 0; i < 2; ++i) {
      tilt_torque[i] = -tilt_stiffness * data_->qpos[4 + i] - tilt_damping * data_->qvel[4 + i];
    }
    apply(force, tilt_torque);
    mj_step2(model_, data_);
  }
}

Eigen::Vector2d SimulationCell::tilt() const { return {data_->qpos[4], data_->qpos[5]}; }

ToolVector SimulationCell::pose() const {
  return {data_->qpos[0], data_->qpos[1], data_->qpos[2], data_->qpos[3]};
}

ToolVector SimulationCell::velocity() const {
  return {data_->qvel[0], data_->qvel[1], data_->qvel[2], data_->qvel[3]};
}

Eigen::Matrix<double, 6, 1> SimulationCell::contact_wrench() const {
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
  const Eigen::Vector3d tcp(data_->qpos[0], data_->qpos[1], data_->qpos[2]);
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& contact = data_->contact[i];
    const bool tool1 = model_->geom_bodyid[contact.geom1] == tool_body_;
    const bool tool2 = model_->geom_bodyid[contact.geom2] == tool_body_;
    if (tool1 == tool2) continue;
    mjtNum local[6];
    mj_contactForce(model_, data_, i, local);
    // The contact frame's rows are its axes (normal first); the force acts on geom2, pointing
    // from geom1 to geom2 along the normal.
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    for (int axis = 0; axis < 3; ++axis) {
      force += local[axis] * Eigen::Vector3d(contact.frame[3 * axis], contact.frame[3 * axis + 1],
                                             contact.frame[3 * axis + 2]);
    }
    if (tool1) force = -force;
    const Eigen::Vector3d at(contact.pos[0], contact.pos[1], contact.pos[2]);
    wrench.head<3>() += force;
    wrench.tail<3>() += (at - tcp).cross(force);
  }
  return wrench;
}

double SimulationCell::time() const { return data_->time; }

int SimulationCell::warnings() const {
  int total = 0;
  for (int i = 0; i < mjNWARNING; ++i) total += data_->warning[i].number;
  return total;
}

}  // namespace seek::sim
