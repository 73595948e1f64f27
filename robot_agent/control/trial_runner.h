#pragma once
// One robot trial, cycle by cycle: the FRI remote's state machine of seek-agent.
//
//   idle         monitor mode, mirroring the commanded pose; on the program's kTrialReady(n):
//                record the start, ask for a plan               -> awaiting plan
//   awaiting     the robot holds; the plan arrives (or the planner gives up)    -> ready
//   ready        remote kReady(n); mirroring until the controller enters command mode
//   taring       the robot holds still in free space; the wrist sensor's mean reading over the
//                tare window is its offset (the tool's weight, the zero's drift), subtracted
//                from every reading of the trial; no steady window within the patience ends
//                the trial before any motion (kSensorFault)                      -> touching
//   touching     the setpoint descends until the surface pushes back: the contact height, from
//                which the press (a setpoint below it) and success are measured; no surface
//                within the touch travel ends the trial (kNoContact); a surface deeper than the
//                success depth below the start is a bore's bottom (the start was over the hole,
//                which the program places within that depth of the surface)
//   running      the plan, through SearchController and CommandFilter (a dry run: lifted to
//                dry_run.height above the contact height first, then the plan in the air, no
//                press, no feed-forward, no reflex, one plan; a contact ends it); monitors:
//                success (seated to the engagement depth below the contact height for the hold
//                time), force (fri::PeakForce's low-pass; past the engagement depth the force
//                is the part landing on the bore's bottom, a success),
//                deviation from the setpoint, link quality, timeout, and the cell's safety
//                envelope (tool speed, workspace box, a frozen force reading); at the plan's end a
//                continuation plan from where it ended (asked for when the plan began, so
//                it is planned while the plan runs), or the end    -> ramp down
//                the hole-found reflex: the tool falls the trigger depth below the contact
//                height                                                          -> seating
//   seating      the plan pauses; the lateral setpoint freezes where the tool is, compliant,
//                no feed-forward, pressing; seated ends the trial (success); not seated within
//                the seat time, or risen back out, resumes the plan where it paused
//   continuing   holding (still pressing, still watching for success) until the next plan
//   ramp down    the superposed wrench fades out and the setpoint settles on the tool
//   finishing    remote kDone(n, outcome) until the controller is back in monitor mode
//   recording    (recording mode) zero stiffness: the teacher moves the robot; samples out
// The controller leaving command mode on its own ends the trial at once (controller fault or
// link quality). Never a setpoint jump: every command passes the CommandFilter.
//
// Real-time safe: no allocation, no locks, no blocking; everything slow is behind TrialIo.

#include <array>
#include <cstdint>
#include <limits>

#include "robot_agent/control/search_controller.h"
#include "robot_agent/control/trajectory.h"
#include "services/fri/controller_fault.h"
#include "services/fri/handshake.h"
#include "services/fri/peak_force.h"
#include "services/kinematics/path_check.h"

namespace seek::control {

// The hole-found reflex (ConnTact's "z fell below the surface", vendors' position-conditioned
// search end): what a trial does when the tool dips into the hole's chamfer.
struct ReflexSettings {
  bool enabled = true;
  // m below the contact height that says the tool is over the hole. Default: 0.4 of the hole's
  // chamfer (TrialSettings from the part's chamfer, agent config reflex.chamfer), so that the
  // tool is on the chamfer's slope (a dip of 0.85 mm less its distance from the axis), and
  // twenty times a flat surface's give under the press (0.01 mm, services/sim/README.md).
  double trigger_depth = 0.0002;
  double lateral_stiffness = 100;  // N/m in the plane while seating: the chamfer centres the tool
  double press_force = 0;          // N onto the surface while seating; 0: the trial's own press
  double seat_time = 1.0;          // s to seat before the plan resumes
  double rise_time = 0.05;         // s back above half the trigger depth: risen out, resume
};

// One trigger of the reflex, for the trial's record.
struct ReflexTrigger {
  double time = 0;   // s into the trial
  double depth = 0;  // m below the contact height at the trigger
  bool seated = false;
  ToolVector position = ToolVector::Zero();  // search frame, where the lateral setpoint froze
};
inline constexpr int kMaxRecordedTriggers = 16;  // a trial's first; TrialEvent counts them all

// The cell's safety envelope, beside the force and deviation limits: the measured tool's speed
// and workspace, and a force/torque reading that stops changing. Leaving it ends the trial with
// a ramp to hold, before the KRC's own limits (T1: 250 mm/s) would trip.
struct SafetyEnvelope {
  double max_tool_speed = 0.2;  // m/s, low-passed over kSpeedTimeConstant (a pose jump trips it)
  Eigen::Vector3d box_min = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Vector3d box_max = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  // Samples of a bitwise unchanged wrench in contact, while the tool moved frozen_travel: no
  // real sensor reads the same while sliding (noise alone changes its last bits).
  int frozen_sensor_samples = 100;
  double frozen_travel = 0.0005;                       // m
  static constexpr double kSpeedTimeConstant = 0.005;  // s: above contact chatter
};

// Taring the wrist sensor (ATI's "bias": with the tool still and in free space) before each
// trial's touch. The offset is kept in the sensor's frame, so it turns with the tool about z as
// a sensor's own offset does.
struct TareSettings {
  bool enabled = true;
  double window = 0.1;         // s averaged (100 samples at 1 kHz: the noise mean's std / 10)
  double max_noise = 0.5;      // N, std of each force component over the window: steady
  double max_motion = 0.0002;  // m the tool may move during the window: still
  double patience = 2.0;       // s of windows before the trial ends unsteady
};

// The limit of the envelope a plan would cross, and its configuration key ("envelope.x_max").
enum class EnvelopeLimit {
  kNone,
  kXMin,
  kXMax,
  kYMin,
  kYMax,
  kToolSpeed,
  kJointRange,  // the arm's (kinematics::PathLimit)
  kJointSpeed,
  kSingularMargin,
  kReach
};
const char* config_key(EnvelopeLimit limit);

// A plan refused before the tool moved along it: the earliest of its outermost waypoints (its
// hull's) past the box, or its fastest step past the speed limit.
struct PlanRefusal {
  int plan = -1;  // which of the trial's plans (0: the first); -1: none refused
  Eigen::Index waypoint = 0;
  EnvelopeLimit limit = EnvelopeLimit::kNone;
  // The waypoint's coordinate (m, base frame) or the speed to it (m/s); for the arm's limits,
  // as kinematics::PathVerdict has it (rad, rad/s, m/rad, m).
  double value = 0;
  double bound = 0;  // the limit's
  int joint = -1;    // 0..6 (A1..A7) for a joint's limit
};

// The dry run of a plan, the first day's first motion (seek-agent --dry-run): after the touch
// the tool lifts to `height` above the surface and runs the trial's first plan in the air, no
// press, no feed-forward, no reflex, at most `max_speed` (T1's 250 mm/s), with a person
// watching. A force above `contact_force` (it met something) ends it as a force limit.
struct DryRunSettings {
  bool enabled = false;
  double height = 0.005;     // m above the touched surface
  double max_speed = 0.25;   // m/s: a plan faster is refused before it runs
  double contact_force = 4;  // N: the plan touched something in the air
};

struct TrialSettings {
  // m along the insertion axis (-z) below the contact height: seated (the engagement depth)
  double success_depth = 0.010;
  double success_hold = 0.05;      // s
  double force_limit = 80;         // N, on the force low-passed as fri::PeakForce does
  double touch_speed = 0.005;      // m/s the setpoint descends to find the surface
  double touch_stiffness = 1000;   // N/m along z while touching
  double touch_force = 2;          // N pushing back that marks the surface
  double touch_travel = 0.03;      // m below the start without a surface: no contact
  double deviation_limit = 0.025;  // m between setpoint and tool in the plane
  double deviation_time = 0.1;     // s it may last
  // The link quality below which the trial ends (after link_grace): BAD still commands, as the
  // controller does (seek-sim's default stop threshold, services/sim/README.md).
  fri::Quality min_link_quality = fri::Quality::kBad;
  double link_grace = 0.02;        // s of link quality below min_link_quality tolerated
  double trial_timeout = 600;      // s in command mode
  double plan_end_settle = 0.5;    // s after a plan's last waypoint before it counts as run out
  int max_continuations = 2;       // further plans from where one ran out (< kMaxPlansPerTrial)
  double ramp_time = 0.3;          // s
  bool recording = false;          // recording mode: zero stiffness, samples out
  double recording_period = 0.01;  // s between recorded (or traced) samples
  bool trace = false;  // trace every trial: samples out, each before the trial's outcome
  ReflexSettings reflex;
  SafetyEnvelope envelope;
  TareSettings tare;
  DryRunSettings dry_run;
};

enum class Phase {
  kIdle,
  kAwaitingPlan,
  kReady,
  kTaring,
  kTouching,
  kRunning,
  kSeating,
  kContinuing,
  kRampDown,
  kFinishing,
  kRecording
};
const char* to_string(Phase phase);

struct PlanRequest {
  int trial = 0;
  int continuation = 0;
  ToolVector start = ToolVector::Zero();  // search frame
  // Where the arm is when the plan is asked for, for its kinematic walk: the search frame's
  // origin (base frame; for a first plan, the pose command mode will begin at), the measured
  // tool pose and joints.
  ToolVector origin = ToolVector::Zero();
  double yaw = 0;  // of the search frame's x axis (SearchController::yaw)
  ToolVector pose = ToolVector::Zero();
  std::array<double, fri::kJoints> joints{};
};

// The plan walked through the LWR4+'s kinematics from where `request` found the arm, into
// plan->arm (the loop refuses a plan whose walk met a limit). Off the loop: it allocates.
// `walked`, if given, gets the joints along it.
void walk_through_arm(const PlanRequest& request, const kinematics::PathLimits& limits,
                      ExecutablePlan* plan, kinematics::JointPath* walked = nullptr);

// A trial's plans: the first and up to 100 continuations (the agent's limit).
inline constexpr int kMaxPlansPerTrial = 101;

struct TrialEvent {
  enum class Kind { kBegin, kOutcome };
  Kind kind = Kind::kBegin;
  int trial = 0;
  std::int32_t campaign = 0;
  ToolVector start_pose = ToolVector::Zero();  // base frame
  fri::TrialOutcome outcome = fri::TrialOutcome::kNone;
  double time_to_success = 0;
  double duration = 0;
  double path_covered = 0;    // m (rotations as arcs of 1 cm)
  double max_force = 0;       // N, fri::PeakForce over the trial (what force_limit watches)
  double contact_height = 0;  // m, base z of the surface found at the start
  int plans = 0;
  // Every plan run, in order: with plan_time, the path the trial travelled.
  std::array<std::array<char, 40>, kMaxPlansPerTrial> plan_ids{};
  std::array<char, 40> skill_id{};  // of the first plan: every plan of a trial has the same
  std::uint64_t seed = 0;           // of the first plan
  // Where the hole was (success only): the seated pose in the search frame.
  bool found = false;
  ToolVector found_position = ToolVector::Zero();
  double plan_time = 0;  // s into the last plan when the trial ended
  // The controller's error when it left command mode on its own (fri/controller_fault.h).
  std::uint16_t controller_error = 0;
  // The hole-found reflex: how often it triggered, and the first kMaxRecordedTriggers.
  int triggers = 0;
  std::array<ReflexTrigger, kMaxRecordedTriggers> trigger{};
  // The wrist sensor's offset the tare subtracted: fx, fy, fz (N), tz (Nm), sensor frame.
  bool tared = false;
  ToolVector tare = ToolVector::Zero();
  PlanRefusal refusal;
};

struct RecordingSample {
  int trial = 0;
  double time = 0;
  ToolVector pose = ToolVector::Zero();
  ToolVector wrench = ToolVector::Zero();          // environment on the tool, base axes
  bool last = false;                               // the recording ends with this sample
  ToolVector setpoint = ToolVector::Zero();        // traces only: the impedance setpoint
  ToolVector command_wrench = ToolVector::Zero();  // traces only: the superposed wrench
  Phase phase = Phase::kRecording;                 // traces only
  fri::Quality quality = fri::Quality::kPerfect;   // traces only
};

// The shell's side of the loop. Every method is called from the real-time thread and must be
// real-time safe (lock-free queues, atomics).
class TrialIo {
 public:
  virtual ~TrialIo() = default;
  virtual void request_plan(const PlanRequest& request) = 0;
  virtual ExecutablePlan* take_plan() = 0;      // the next plan, or nullptr if none yet
  virtual bool planner_gave_up(int trial) = 0;  // no plan will come for this trial
  virtual void retire_plan(ExecutablePlan* plan) = 0;
  virtual void event(const TrialEvent& event) = 0;
  virtual void record(const RecordingSample& sample) = 0;
};

class TrialRunner {
 public:
  TrialRunner(const ControllerSettings& controller, const CommandLimits& limits,
              const TrialSettings& trial, TrialIo& io);
  ~TrialRunner();

  // One cycle: the answer to `state`, `dt` s after the last one (the impedance command and the
  // KRL handshake; agent::FriCycle encodes it onto the wire). The one function that runs every
  // period: real-time safe (no allocation, no lock, no blocking call;
  // tests/integration/realtime_allocation_test.cpp).
  CycleAnswer cycle(const RobotState& state, double dt);

  // The controller has gone silent (no measurement for a while): the trial, if any, ends now
  // with kLinkQuality - there is no one left to hand it back to. Real-time safe.
  void connection_lost();

  // The agent stops: the current trial ends (kStopped) and no new one starts.
  void request_stop() { stop_requested_ = true; }
  // Setup, before the first cycle: a trial an earlier run of the remote began and the journal
  // closed as interrupted. If the program still offers it, it is ended (kDone, kInterrupted)
  // rather than run again under an id that already has its outcome.
  void set_interrupted_trial(std::int32_t campaign, int trial) {
    interrupted_campaign_ = campaign;
    interrupted_trial_ = trial;
  }
  Phase phase() const { return phase_; }
  int trial() const { return trial_; }
  bool stopped() const { return stop_requested_ && phase_ == Phase::kIdle; }

 private:
  // A phase's answer to one cycle: what to command, and the handshake state to report.
  struct Answer {
    ImpedanceCommand command;
    fri::RemoteState remote = fri::RemoteState::kIdle;
    bool orphaned = false;  // a trial running that this runner did not start: end it
  };
  Answer answer(const RobotState& state, double dt);  // the current phase's
  Answer hold(const RobotState& state, fri::RemoteState remote) const;
  Answer idle(const RobotState& state);                  // waiting for the program to offer a trial
  Answer awaiting_plan(const RobotState& state);         // the trial's first plan
  Answer ready(const RobotState& state);                 // until the controller is in command mode
  Answer taring(const RobotState& state);                // holding still: the sensor's offset
  Answer searching(const RobotState& state, double dt);  // touch, run, seat or continue
  Answer running(double dt);                             // along the plan
  Answer continuing();                                   // holding for the next plan
  Answer ramping_down(const RobotState& state, double dt);
  Answer finishing(const RobotState& state);  // until the controller is back in monitor mode
  Answer recording(const RobotState& state, double dt);  // a demonstration, hands on the tool

  void begin_trial(const RobotState& state);
  void finish(fri::TrialOutcome outcome, bool ramp);
  void succeed(const RobotState& state);           // seated: record where, and end with the ramp
  ExecutablePlan* take_plan(int continuation);     // this trial's, or nullptr; drops stale ones
  void start_plan(ExecutablePlan* plan);           // and asks for the next continuation
  bool watch(const RobotState& state, double dt);  // monitors; true if the trial ended
  // true: the trial ends (set). `step`: the measured pose's change since the last cycle.
  bool leaves_envelope(const RobotState& state, const ToolVector& step, double dt);
  // Before the tool moves along a plan: its hull against the workspace box and its fastest
  // step against the tool speed limit, once (bounded by the hull, no allocation). true:
  // refused, the trial ends.
  bool plan_leaves_envelope(const ExecutablePlan& plan);
  void emit_outcome();
  ImpedanceCommand running_command(double dt);
  ImpedanceCommand touching_command(const RobotState& state);
  bool reflex_triggers(const RobotState& state);  // true: seating begins (its command is set)
  void begin_seating(const RobotState& state);
  bool seating_ends(const RobotState& state, double dt);  // true: the plan resumes
  ToolVector recorded_wrench(const RobotState& state);    // the mean since the last sample

  SearchController controller_;
  CommandFilter filter_;
  TrialSettings settings_;
  TrialIo& io_;
  Phase phase_ = Phase::kIdle;
  bool stop_requested_ = false;
  int trial_ = 0;
  int last_trial_ = 0;
  std::int32_t campaign_ = 0;
  std::int32_t last_campaign_ = 0;
  int interrupted_trial_ = 0;  // 0: none
  std::int32_t interrupted_campaign_ = 0;
  ExecutablePlan* plan_ = nullptr;
  bool plan_checked_ = false;  // against the envelope, once the search frame is known
  double lifted_ = 0;          // dry run: m above the contact height so far
  Eigen::Index cursor_ = 0;
  double plan_time_ = 0;   // s into the current plan
  double trial_time_ = 0;  // s in command mode
  double phase_time_ = 0;  // s in the current phase
  int continuations_ = 0;
  fri::TrialOutcome outcome_ = fri::TrialOutcome::kNone;
  TrialEvent record_{};
  bool outcome_pending_ = false;
  ToolVector last_pose_ = ToolVector::Zero();
  double start_z_ = 0;
  double contact_z_ = 0;  // the surface found while touching
  double deep_time_ = 0;
  double deviation_time_ = 0;
  double speed_ = 0;  // m/s, low-passed
  ToolVector unchanged_wrench_ = ToolVector::Zero();
  Eigen::Vector3d unchanged_since_ = Eigen::Vector3d::Zero();  // where the wrench last changed
  int unchanged_samples_ = 0;
  double bad_link_time_ = 0;
  fri::PeakForce force_;
  ToolVector measured_pose_ = ToolVector::Zero();  // this cycle's, for a plan request
  std::array<double, fri::kJoints> measured_joints_{};
  ImpedanceCommand last_command_;
  ImpedanceCommand seating_command_;
  bool reflex_armed_ = true;  // re-armed once the tool is back near the surface
  double risen_time_ = 0;
  double next_recording_ = 0;
  ToolVector wrench_sum_ = ToolVector::Zero();
  int wrench_count_ = 0;
  // The tare: this trial's offset (sensor frame) and the window being averaged.
  ToolVector tare_ = ToolVector::Zero();
  ToolVector tare_sum_ = ToolVector::Zero(), tare_squares_ = ToolVector::Zero();
  int tare_samples_ = 0;
  Eigen::Vector3d tare_from_ = Eigen::Vector3d::Zero();  // where the window began
  double tare_window_time_ = 0;
};

}  // namespace seek::control
