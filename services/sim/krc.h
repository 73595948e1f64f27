#pragma once
// The controller role of seek-sim: what a KRC running FRI does each sample period.
//
// Monitor mode: the robot holds its commanded pose (a stiff position hold), which the robot
// program moves (program_move.h); measurements flow; commands are answered to but not acted on.
// Command mode (entered only by the robot program's friStart, and only while the link quality
// is at least OK): the remote's Cartesian impedance command drives the tool (cell.h's law).
// A missed answer is bridged: the first by extrapolating the last commanded motion one period,
// the next ones by holding that setpoint, for up to `bridge_time`. The controller drops back to
// monitor mode and holds the tool where it is, with an error (controller_fault.h), when
//   - the graded link quality (fri::LinkGrading) falls below `stop_below`;
//   - answers stay missing for longer than `bridge_time`;
//   - cmdFlags change during command mode;
//   - the setpoint is uninitialised (all zero: "FRI interpolation error") or jumps more than
//     the jump limit in one period;
//   - stiffness, damping or the superposed wrench leave their documented ranges.
// (A command with a NaN in it never gets here: the decoder drops it, and it counts as missed.)
//
// Real-time safe per tick: no allocation, no locks, no I/O (the sockets are the shell's).

#include <cstdint>
#include <string_view>

#include "services/fri/controller_fault.h"
#include "services/fri/link_statistics.h"
#include "services/fri/packets.h"
#include "services/sim/arm.h"
#include "services/sim/cell.h"
#include "services/sim/wrist_sensor.h"

namespace seek::sim {

// The position hold of monitor mode. A KRC holds position with stiff joint servos with integral
// action and rests where it is told; seek-sim's hold is a stiff spring with integral action
// that stops integrating within `tolerance` (a fifth of the tightest part's radial clearance,
// 10 um: services/sim/README.md "The parts"). The spring is stiff enough that the slip after a
// breakaway, (static - sliding friction) / stiffness = 5 um, does not carry the tool far out of
// that dead band again (hunting).
struct HoldParameters {
  double stiffness = 300000;    // N/m
  double stiffness_rz = 200;    // Nm/rad
  double integral_time = 0.05;  // s: the integral matches the spring's force in this time
  double tolerance = 2e-6;      // m: no integration closer than this
  double tolerance_rz = 1e-4;   // rad
  double integral_limit = 10, integral_limit_rz = 1;  // N, Nm: anti-windup
  double settled_speed = 1e-4;  // m/s: settled when within tolerance and slower than this
};
inline constexpr HoldParameters kHold{};

struct KrcLimits : fri::ImpedanceRanges {
  double max_step = 0.002;                  // m of setpoint change per period
  double max_step_rz = 0.02;                // rad per period
  double max_force = 150, max_torque = 15;  // N, Nm
};

// How the controller judges the link (each a seek-sim flag; defaults and their sources in
// services/sim/README.md "The KRC's link model").
struct KrcLinkModel {
  fri::LinkGrading grading;
  // Below this grade command mode ends. UNACCEPTABLE is the grade that means "no commanding";
  // BAD still commands, as a KRC does while it warns.
  fri::Quality stop_below = fri::Quality::kBad;
  // s of consecutive missing answers bridged before a safe stop: 20 ms, libfranka's 20 lost
  // packets at 1 kHz (FRI.md "Modern analogs"), at least one period.
  double bridge_time = 0.020;
};

class KrcController {
 public:
  KrcController(SimulationCell& cell, double period, KrcLimits limits = {}, KrcLinkModel link = {});

  // Fills the measurement for this period (state, quality, statistics, poses, wrench, the
  // robot program's KRL data) and records that it is being sent at wall time `now` (s).
  void measure(fri::Measurement* out, std::uint16_t sequence, double now);
  // The remote's answer to the last measurement, or nullptr if none came in time; then the
  // physics advances one period.
  void advance(const fri::Command* command, double now);

  // Robot program interface.
  bool fri_start();  // false unless in monitor mode with a link of at least OK quality
  void fri_stop();
  // Setup (before the link starts) and tests only: the tool placed at `pose` at rest and held.
  void hold_at(const ToolVector& pose);
  // Monitor mode: the program's motion (program_move.h) commands the position hold, one period
  // at a time. Ignored in command mode, where the remote commands.
  void move_hold(const ToolVector& pose);
  const ToolVector& commanded() const { return commanded_; }
  // Monitor mode: within the hold's tolerance of the commanded pose, and still.
  bool settled() const;
  // Monitor mode: the settled tool rests exactly still (SimulationCell::rest) until friStart
  // or until this is cleared; the robot program sets it while it offers a trial.
  void set_resting(bool resting) { resting_ = resting; }
  // The wrist sensor whose reading the measurement carries (ideal unless set; before the link
  // starts).
  void set_wrist_sensor(WristSensor sensor) { sensor_ = std::move(sensor); }
  // A force on the tool from outside the controller (a teacher's hand), world axes.
  void set_external_force(const ToolVector& force) { external_force_ = force; }
  fri::State state() const { return state_; }
  fri::Quality quality() const { return quality_; }
  fri::ControllerFault fault() const { return fault_; }
  const fri::KrlData& remote_krl() const { return remote_krl_; }
  fri::KrlData& program_krl() { return program_krl_; }
  // Missed answers bridged in command mode so far (extrapolated or held).
  std::uint64_t bridged() const { return bridged_; }
  // Seconds the link has been at least OK without a break.
  double good_link_time() const { return good_link_time_; }
  const fri::LinkSummary& link() const { return link_summary_; }
  // |contact force| of the last measurement at the wire's float32 precision: what an ideal
  // sensor sends (the truth's peak force; the wire carries the wrist sensor's reading).
  double measured_force() const { return measured_force_; }
  SimulationCell& cell() { return cell_; }
  double period() const { return period_; }

 private:
  void drop_to_monitor(fri::ControllerFault fault);
  void integrate_hold();
  ToolVector hold_error() const;  // commanded - measured, rz the short way round
  fri::ControllerFault check(const fri::Command& command) const;

  SimulationCell& cell_;
  double period_;
  KrcLimits limits_;
  KrcLinkModel link_;
  fri::State state_ = fri::State::kMonitor;
  fri::Quality quality_ = fri::Quality::kBad;
  fri::ControllerFault fault_ = fri::ControllerFault::kNone;
  fri::LinkStatistics statistics_;
  fri::LinkSummary link_summary_;
  std::uint16_t last_sequence_ = 0;
  double good_link_time_ = 0;
  ImpedanceTarget target_;                         // what the servo tracks now
  ToolVector hold_integral_ = ToolVector::Zero();  // monitor mode: the hold's integral force
  bool resting_ = false;
  ToolVector external_force_ = ToolVector::Zero();
  WristSensor sensor_;
  ReportedArm measured_arm_, commanded_arm_;        // the LWR4+'s joints for the two poses
  ToolVector commanded_ = ToolVector::Zero();       // the commanded pose (cmdCartPos)
  ToolVector commanded_step_ = ToolVector::Zero();  // its change over the last answered period
  double missing_time_ = 0;                         // s of answers missing in a row
  std::uint64_t bridged_ = 0;
  std::uint32_t command_flags_ = 0;  // latched at friStart
  fri::KrlData remote_krl_{};        // $FRI_FRM_* of the last command
  fri::KrlData program_krl_{};       // $FRI_TO_* the program sends
  double measured_force_ = 0;
};

using fri::frame_of;
using fri::tool_pose_of;

}  // namespace seek::sim
