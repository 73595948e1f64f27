#pragma once
// The value types of seek's robot side, in the base frame of the robot. The tool moves in
// x, y, z (m) and rotates about z (rad); about x and y the impedance holds it upright with its own
// tilt stiffness (the paper held those rotations fixed). Wrenches are [Fx Fy Fz Tz] (N, Nm) in base
// axes.

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "services/fri/handshake.h"
#include "services/fri/packets.h"

namespace seek::control {

using ToolVector = Eigen::Vector4d;  // x, y, z, rz  or  Fx, Fy, Fz, Tz

// A planar vector turned by `angle` about z: from the tool's or the search frame's axes into the
// base's, or back with -angle.
// Written out rather than Eigen::Rotation2D, whose product may fuse multiply-adds where the
// target has FMA: the same plan and trial must be the same bits on every machine.
inline Eigen::Vector2d turned(const Eigen::Vector2d& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// What one measurement says, in seek's terms.
struct RobotState {
  double time = 0;  // controller clock, s
  // s the controller's samples are apart (its command period); 0 when it did not say.
  double sample_period = 0;
  fri::State fri_state = fri::State::kOff;
  fri::Quality quality = fri::Quality::kInvalid;
  ToolVector pose = ToolVector::Zero();       // measured
  ToolVector commanded = ToolVector::Zero();  // cmdCartPos: what the controller holds or tracks
  ToolVector wrench = ToolVector::Zero();     // the environment's wrench on the tool, base axes
  std::array<double, fri::kJoints> joints{};  // measured, rad (A1..A7)
  fri::ProgramState program = fri::ProgramState::kIdle;
  int trial = 0;
  int trials = 0;
  std::int32_t campaign = 0;
  bool drives_on = false;
  std::uint16_t error = 0;
};

// One cycle's Cartesian impedance command (paper eqs. 9-10): the controller applies
//   f = K (setpoint - x) + D(damping) + wrench.
struct ImpedanceCommand {
  ToolVector setpoint = ToolVector::Zero();
  ToolVector stiffness = ToolVector::Zero();       // N/m x3, Nm/rad
  ToolVector damping = ToolVector::Constant(0.7);  // normalised
  ToolVector wrench = ToolVector::Zero();          // superposed, base axes
  double stiffness_tilt = 100;                     // Nm/rad about the tool's x and y
};

// The remote's side of the KRL handshake (services/fri/handshake.h): where it is, for which
// trial, and that trial's outcome once it is done.
struct HandshakeReport {
  fri::RemoteState state = fri::RemoteState::kIdle;
  std::int32_t trial = 0;
  fri::TrialOutcome outcome = fri::TrialOutcome::kNone;
};

// The trial runner's answer to one measurement.
struct CycleAnswer {
  ImpedanceCommand command;
  HandshakeReport handshake;
};

// Decodes a measurement's fields. Real-time safe.
RobotState robot_state_of(const fri::Measurement& measurement);
// Encodes an answer into an FRI command for Cartesian impedance (setpoint, stiffness, damping,
// the superposed wrench in the tool frame, the KRL handshake); the header is the caller's.
// Real-time safe.
void encode(const CycleAnswer& answer, double measured_rz, fri::Command* out);

using fri::frame_of;
using fri::tool_pose_of;

}  // namespace seek::control
