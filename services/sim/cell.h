#pragma once
// The simulated cell: MuJoCo physics of the tool against the fixture, driven by the KRC's
// Cartesian impedance law (services/fri/README.md), per tool coordinate q = (x, y, z, rz) and
// the two tilts:
//   f = K (q_cmd - q) - 2 zeta sqrt(K m) dq/dt + f_add
// with the commanded stiffness K, normalised damping zeta and superposed wrench f_add (world
// axes), m the tool's apparent mass (inertia for rotations). The law runs between mj_step1 and
// mj_step2, where MuJoCo expects user forces. The arm's friction acts on top, as MuJoCo's
// frictionloss constraint whose bound follows the Stribeck curve: static friction at rest,
// falling to sliding friction over the Stribeck velocity, and, while the tool slides, directed
// against its translational velocity as a whole (an axis that does not move meets none).
// Gravity is compensated (off).

#include <Eigen/Core>
#include <string>

#include "services/sim/scene.h"

struct mjModel_;
struct mjData_;

namespace seek::sim {

using ToolVector = Eigen::Vector4d;  // x, y, z (m), rz (rad)

struct ImpedanceTarget {
  ToolVector setpoint = ToolVector::Zero();
  ToolVector stiffness = ToolVector::Zero();                // N/m x3, Nm/rad
  ToolVector damping_ratio = ToolVector::Zero();            // normalised
  ToolVector added_wrench = ToolVector::Zero();             // Fx Fy Fz (N), Tz (Nm), world axes
  Eigen::Vector2d tilt_setpoint = Eigen::Vector2d::Zero();  // rad about the tool's x, y
  double tilt_stiffness = 100;                              // Nm/rad
  double tilt_damping_ratio = 0.7;
};

class SimulationCell {
 public:
  // Loads the scene's MJCF; throws std::runtime_error with MuJoCo's message if it fails.
  explicit SimulationCell(const Scene& scene);
  ~SimulationCell();
  SimulationCell(const SimulationCell&) = delete;
  SimulationCell& operator=(const SimulationCell&) = delete;

  // Puts the tool at `pose` at rest, tilted by `tilt` (rad about its x, y).
  void reset(const ToolVector& pose, const Eigen::Vector2d& tilt = Eigen::Vector2d::Zero());
  // Advances by `duration` (a whole number of physics steps) under the impedance law.
  void step(const ImpedanceTarget& target, double duration);
  // Advances the clock by `duration` with the tool exactly still where it is: a settled
  // position hold while the robot program waits for the remote, so that how long the remote
  // takes (wall-clock time in lockstep) never reaches the physics.
  void rest(double duration);
  // With a hand's force on the tool instead (zero stiffness: gravity-compensation mode), the
  // tilt held upright by `tilt_stiffness`.
  void step_with_force(const ToolVector& force, double duration, double tilt_stiffness = 100);

  ToolVector pose() const;
  Eigen::Vector2d tilt() const;  // rad about the tool's x and y
  ToolVector velocity() const;
  // The wrench the fixture exerts on the tool, about the TCP, world axes [Fx Fy Fz Tx Ty Tz].
  Eigen::Matrix<double, 6, 1> contact_wrench() const;
  double time() const;
  // MuJoCo warnings raised so far (any is a fault of the scene or the step).
  int warnings() const;
  const Scene& scene() const { return scene_; }
  double timestep() const;
  double mass() const { return scene_mass_; }

 private:
  void apply(const ToolVector& force, const Eigen::Vector2d& tilt_torque);
  void update_friction();  // the friction bounds for the velocity (the Stribeck curve)

  Scene scene_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  int tool_body_ = -1;
  double scene_mass_ = 0;
  double inertia_z_ = 0;
  double inertia_tilt_ = 0;
};

}  // namespace seek::sim
