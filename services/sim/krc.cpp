#include "services/sim/krc.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace seek::sim {
namespace {

// The KRC's own position hold in monitor mode: a stiff spring, and integral action (in
// advance()) that rests the tool where it is told against the arm's static friction.
ImpedanceTarget hold_target(const ToolVector& pose) {
  ImpedanceTarget t;
  t.setpoint = pose;
  t.stiffness = {kHold.stiffness, kHold.stiffness, kHold.stiffness, kHold.stiffness_rz};
  t.damping_ratio = {0.8, 0.8, 0.8, 0.8};
  t.tilt_stiffness = 200;
  t.tilt_damping_ratio = 0.8;
  return t;
}

bool all_zero(const fri::Frame& frame) {
  for (float v : frame) {
    if (v != 0) return false;
  }
  return true;
}

}  // namespace

KrcController::KrcController(SimulationCell& cell, double period, KrcLimits limits,
                             KrcLinkModel link)
    : cell_(cell), period_(period), limits_(limits), link_(link) {
  hold_at(cell.pose());
}

void KrcController::hold_at(const ToolVector& pose) {
  cell_.reset(pose);
  hold_integral_.setZero();
  commanded_ = pose;
  target_ = hold_target(pose);
}

void KrcController::move_hold(const ToolVector& pose) {
  if (state_ != fri::State::kMonitor) return;
  commanded_ = pose;
  target_ = hold_target(pose);
}

void KrcController::measure(fri::Measurement* m, std::uint16_t sequence, double now) {
  statistics_.sent(sequence, now);
  last_sequence_ = sequence;
  link_summary_ = statistics_.summary();
  quality_ = fri::grade(link_summary_, period_, link_.grading);

  m->header.send_sequence = sequence;
  m->header.reflected_sequence = 0;
  m->krl = program_krl_;
  fri::InterfaceState& s = m->interface;
  s.timestamp = static_cast<float>(cell_.time());
  s.state = state_;
  s.quality = quality_;
  s.desired_measurement_period = static_cast<float>(period_);
  s.desired_command_period = static_cast<float>(period_);
  s.safety_limits = 0;
  s.answer_rate = link_summary_.answer_rate;
  s.latency = link_summary_.latency;
  s.jitter = link_summary_.jitter;
  s.miss_rate = link_summary_.miss_rate;
  s.miss_counter = link_summary_.miss_counter;
  m->robot.power = 0x7F;
  m->robot.control = state_ == fri::State::kCommand ? fri::ControlStrategy::kCartesianImpedance
                                                    : fri::ControlStrategy::kJointPosition;
  m->robot.error = fault_ == fri::ControllerFault::kNone ? 0 : static_cast<std::uint16_t>(fault_);
  m->robot.warning = 0;

  const ToolVector pose = cell_.pose();
  // The joints of the LWR4+ holding the tool (arm.h): what a KRC reports.
  const kinematics::Joints& measured = measured_arm_.follow(pose);
  const kinematics::Joints& commanded = commanded_arm_.follow(commanded_);
  for (int j = 0; j < fri::kJoints; ++j) {
    m->measured_joint_position[static_cast<std::size_t>(j)] = static_cast<float>(measured[j]);
    m->commanded_joint_position[static_cast<std::size_t>(j)] = static_cast<float>(commanded[j]);
  }
  m->commanded_joint_offset = {};
  m->measured_cartesian_pose = frame_of(pose);
  m->commanded_cartesian_pose = frame_of(commanded_);
  m->commanded_cartesian_offset = frame_of(ToolVector::Zero());
  // The environment's wrench on the tool, in the tool frame (rotated by rz).
  const Eigen::Matrix<double, 6, 1> world = cell_.contact_wrench();
  const double c = std::cos(pose[3]), sn = std::sin(pose[3]);
  Eigen::Matrix<double, 6, 1> tool;
  tool << c * world[0] + sn * world[1], -sn * world[0] + c * world[1], world[2],
      c * world[3] + sn * world[4], -sn * world[3] + c * world[4], world[5];
  // The truth's force is the contact's, at the wire's precision; the wire carries what the
  // wrist sensor reads of it (ideal unless a sensor model is set).
  const auto contact = fri::to_wrench(tool);
  measured_force_ = std::hypot(static_cast<double>(contact[0]), static_cast<double>(contact[1]),
                               static_cast<double>(contact[2]));
  m->estimated_external_wrench =
      sensor_.model().ideal() ? contact : fri::to_wrench(sensor_.read(tool, period_));
  m->measured_joint_torque = {};
  m->estimated_external_joint_torque = {};
  m->jacobian = {};
  m->mass_matrix = {};
  m->gravity = {};
}

fri::ControllerFault KrcController::check(const fri::Command& command) const {
  if (command.flags != command_flags_) return fri::ControllerFault::kFlagsChanged;
  if (all_zero(command.cartesian_pose)) return fri::ControllerFault::kUninitialisedSetpoint;
  const ToolVector setpoint = tool_pose_of(command.cartesian_pose);
  if ((setpoint.head<3>() - commanded_.head<3>()).norm() > limits_.max_step ||
      std::abs(std::remainder(setpoint[3] - commanded_[3], 2 * std::numbers::pi)) >
          limits_.max_step_rz) {
    return fri::ControllerFault::kSetpointJump;
  }
  // The limits apply to the float32 values on the wire.
  auto outside = [](float value, double low, double high) {
    return value < static_cast<float>(low) || value > static_cast<float>(high);
  };
  const auto& k = command.cartesian_stiffness;
  const auto& d = command.cartesian_damping;
  for (int i = 0; i < 3; ++i) {
    if (outside(k[static_cast<size_t>(i)], limits_.min_stiffness, limits_.max_stiffness))
      return fri::ControllerFault::kLimitsExceeded;
  }
  for (int i = 3; i < 6; ++i) {
    if (outside(k[static_cast<size_t>(i)], limits_.min_stiffness_rz, limits_.max_stiffness_rz))
      return fri::ControllerFault::kLimitsExceeded;
  }
  for (int i = 0; i < 6; ++i) {
    if (outside(d[static_cast<size_t>(i)], limits_.min_damping, limits_.max_damping))
      return fri::ControllerFault::kLimitsExceeded;
  }
  const auto& w = command.additional_wrench;
  if (std::hypot(w[0], w[1], w[2]) > limits_.max_force || std::abs(w[3]) > limits_.max_torque) {
    return fri::ControllerFault::kLimitsExceeded;
  }
  return fri::ControllerFault::kNone;
}

void KrcController::advance(const fri::Command* command, double now) {
  if (command && command->header.reflected_sequence == last_sequence_) {
    statistics_.answered(command->header.reflected_sequence, now);
    remote_krl_ = command->krl;
  } else {
    command = nullptr;  // an answer to an older measurement is stale
  }
  good_link_time_ = quality_ >= fri::Quality::kOk ? good_link_time_ + period_ : 0;

  missing_time_ = command ? 0 : missing_time_ + period_;
  if (state_ == fri::State::kCommand) {
    // Answers gone longer than bridging allows is the more specific reason, checked first.
    if (missing_time_ > std::max(link_.bridge_time, period_) + 1e-9) {
      drop_to_monitor(fri::ControllerFault::kAnswersLost);
    } else if (quality_ < link_.stop_below) {
      drop_to_monitor(fri::ControllerFault::kLinkQuality);
    } else if (command) {
      const fri::ControllerFault fault = check(*command);
      if (fault != fri::ControllerFault::kNone) {
        drop_to_monitor(fault);
      } else {
        const ToolVector setpoint = tool_pose_of(command->cartesian_pose);
        commanded_step_ = setpoint - commanded_;
        commanded_ = setpoint;
        const auto& k = command->cartesian_stiffness;
        const auto& d = command->cartesian_damping;
        const double c = std::cos(cell_.pose()[3]), s = std::sin(cell_.pose()[3]);
        const auto& w = command->additional_wrench;  // tool frame [Fx Fy Fz Tz Ty Tx]
        target_.setpoint = setpoint;
        target_.stiffness = {k[0], k[1], k[2], k[3]};
        target_.damping_ratio = {d[0], d[1], d[2], d[3]};
        // KUKA's A, B, C are about z, y, x; the tilt is held by the B and C stiffness.
        target_.tilt_stiffness = std::min(k[4], k[5]);
        target_.tilt_damping_ratio = std::min(d[4], d[5]);
        target_.added_wrench = {c * w[0] - s * w[1], s * w[0] + c * w[1], w[2], w[3]};
      }
    } else {
      // A missed answer: extrapolate the last motion one period, then hold.
      ++bridged_;
      commanded_ += commanded_step_;
      commanded_step_.setZero();
      target_.setpoint = commanded_;
    }
  }
  ImpedanceTarget acting = target_;
  if (state_ == fri::State::kMonitor) {
    if (resting_) {
      cell_.rest(period_);
      return;
    }
    integrate_hold();
    acting.added_wrench += hold_integral_;
  }
  acting.added_wrench += external_force_;
  cell_.step(acting, period_);
}

ToolVector KrcController::hold_error() const {
  ToolVector error = commanded_ - cell_.pose();
  error[3] = std::remainder(error[3], 2 * std::numbers::pi);  // the short way round
  return error;
}

void KrcController::integrate_hold() {
  // Integral action with a dead band: it stops integrating once the tool is within the
  // tolerance, so a tool held still by friction there stays still (no hunting).
  const ToolVector error = hold_error();
  for (int i = 0; i < 4; ++i) {
    const bool rotation = i == 3;
    const double tolerance = rotation ? kHold.tolerance_rz : kHold.tolerance;
    if (std::abs(error[i]) <= tolerance) continue;
    const double gain = (rotation ? kHold.stiffness_rz : kHold.stiffness) / kHold.integral_time;
    const double limit = rotation ? kHold.integral_limit_rz : kHold.integral_limit;
    hold_integral_[i] = std::clamp(hold_integral_[i] + gain * error[i] * period_, -limit, limit);
  }
}

bool KrcController::settled() const {
  const ToolVector error = hold_error();
  return error.head<3>().cwiseAbs().maxCoeff() <= kHold.tolerance &&
         std::abs(error[3]) <= kHold.tolerance_rz &&
         cell_.velocity().head<3>().norm() < kHold.settled_speed;
}

bool KrcController::fri_start() {
  if (state_ != fri::State::kMonitor || quality_ < fri::Quality::kOk) return false;
  state_ = fri::State::kCommand;
  resting_ = false;
  hold_integral_.setZero();
  fault_ = fri::ControllerFault::kNone;
  missing_time_ = 0;
  commanded_step_.setZero();
  command_flags_ = fri::flags::kCartesianImpedance;
  sensor_.begin_command_mode();
  return true;
}

void KrcController::fri_stop() {
  if (state_ == fri::State::kCommand) {
    state_ = fri::State::kMonitor;
    const ToolVector here = cell_.pose();
    commanded_ = here;
    target_ = hold_target(here);
    hold_integral_.setZero();
  }
}

void KrcController::drop_to_monitor(fri::ControllerFault fault) {
  fault_ = fault;
  fri_stop();
}

}  // namespace seek::sim
