#pragma once
// The search law of the 1 kHz loop (paper Sec. III-D, eqs. 9-10): each cycle the plan's
// search-frame waypoint becomes a base-frame impedance setpoint, and its feed-forward wrench
// the superposed wrench:
//   setpoint = origin + Rz(yaw) s(t)   (in the plane; rz = rz0 + s_rz(t))
//   setpoint_z = z_contact - F_press / K_z
//   wrench   = Rz(yaw) a*(t)            (in the plane and about z)
// with origin and rz0 the tool's pose when the trial started, z_contact the surface found then,
// and yaw the taught fixture frame's (a cell's task frame) or, untaught, rz0. The press is a
// setpoint below the surface through the z stiffness, as a KRC user presses: the force eases as the
// tool sinks. F_press is the plan's |Fz| if it carries one. Stiffness: the paper's policy (stiff
// along the motion, compliant across it, so the peg can find the hole's slope) projected onto the
// axes FRI's diagonal Cartesian stiffness has:
//   K_x = K_perp + (K_along - K_perp) d_x^2,  K_y likewise, with d the unit planar velocity;
// or a constant planar stiffness. z is compliant (the tool may sink into the hole).
//
// Every command then passes CommandFilter: finite, within documented limits, and the setpoint
// moves at most a step per cycle (never a jump). Real-time safe: fixed-size maths only.

#include <optional>

#include "robot_agent/control/trajectory.h"
#include "robot_agent/control/types.h"

namespace seek::control {

struct ControllerSettings {
  bool motion_aligned_stiffness = true;
  double stiffness_along = 1500;         // N/m
  double stiffness_perpendicular = 300;  // N/m
  double stiffness_z = 100;              // N/m
  double stiffness_rz = 20;              // Nm/rad
  double stiffness_tilt = 100;           // Nm/rad about x and y: upright, yet able to tilt
  double damping = 0.7;                  // normalised
  double pressing_force = 10;            // N onto the surface, when the plan carries none
  bool feed_forward = true;              // superpose the plan's wrench (paper: yes)
  // The taught fixture frame's yaw in the base frame (rad): the search frame's x axis. Unset:
  // the tool's rz when the trial starts.
  std::optional<double> frame_yaw;
};

// What the agent sends at most: the KRC's impedance ranges, and steps and forces inside the
// KRC's own limits (a margin, so that the agent's sanitiser acts before the controller faults).
struct CommandLimits : fri::ImpedanceRanges {
  double max_step = 0.0015;    // m of setpoint change per cycle (the KRC faults at 2 mm)
  double max_step_rz = 0.015;  // rad per cycle
  double max_force = 100, max_torque = 10;
};

// A search-frame pose in the base frame: the search frame's origin at `origin` (base frame),
// its x axis turned `yaw` from the base's.
ToolVector to_base(const ToolVector& origin, double yaw, const ToolVector& search);

class SearchController {
 public:
  explicit SearchController(const ControllerSettings& settings) : settings_(settings) {}

  // The trial's search frame: the tool's pose when command mode began.
  void set_origin(const ToolVector& origin) {
    origin_ = contact_ = origin;
    yaw_ = yaw_at(origin);
  }
  // The search frame's yaw for an origin: the taught frame's, or the tool's rz there.
  double yaw_at(const ToolVector& origin) const { return settings_.frame_yaw.value_or(origin[3]); }
  const ToolVector& origin() const { return origin_; }
  double yaw() const { return yaw_; }  // the search frame's x axis from the base's
  // The surface's height, found by touching it at the start.
  void set_contact_height(double z) { contact_[2] = z; }

  // The command for a plan sample.
  ImpedanceCommand command(const ExecutablePlan::Sample& sample, bool plan_presses);
  // A search-frame pose in the base frame, and back.
  ToolVector to_base(const ToolVector& search) const;
  ToolVector to_search(const ToolVector& base) const;
  const ControllerSettings& settings() const { return settings_; }

 private:
  ControllerSettings settings_;
  ToolVector origin_ = ToolVector::Zero();
  double yaw_ = 0;
  ToolVector contact_ = ToolVector::Zero();  // the origin on the surface
  Eigen::Vector2d last_direction_ = Eigen::Vector2d::UnitX();
};

class CommandFilter {
 public:
  explicit CommandFilter(const CommandLimits& limits) : limits_(limits) {}

  // Starts from where the controller holds now (the first command equals the last commanded).
  void reset(const ToolVector& commanded) { last_setpoint_ = commanded; }
  // Clamps to the limits, rate-limits the setpoint, replaces anything non-finite by a hold.
  // Returns false if something had to be replaced (a bug upstream; the caller aborts).
  bool apply(ImpedanceCommand& command);
  const ToolVector& last_setpoint() const { return last_setpoint_; }

 private:
  CommandLimits limits_;
  ToolVector last_setpoint_ = ToolVector::Zero();
};

// A command that holds the controller where it is (monitor mode mirroring, safe holds).
ImpedanceCommand hold_command(const ToolVector& at, const ControllerSettings& settings);

}  // namespace seek::control
