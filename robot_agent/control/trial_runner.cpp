#include "robot_agent/control/trial_runner.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace seek::control {
namespace {

constexpr double kRotationLength = 0.01;  // m per rad in the path covered

}  // namespace

const char* config_key(EnvelopeLimit limit) {
  switch (limit) {
    case EnvelopeLimit::kXMin:
      return "envelope.x_min";
    case EnvelopeLimit::kXMax:
      return "envelope.x_max";
    case EnvelopeLimit::kYMin:
      return "envelope.y_min";
    case EnvelopeLimit::kYMax:
      return "envelope.y_max";
    case EnvelopeLimit::kToolSpeed:
      return "envelope.max_tool_speed";
    case EnvelopeLimit::kJointRange:
      return "arm.joint_margin";
    case EnvelopeLimit::kJointSpeed:
      return "arm.speed_share";
    case EnvelopeLimit::kSingularMargin:
      return "arm.singular_margin";
    case EnvelopeLimit::kReach:
      return "arm.reach";
    case EnvelopeLimit::kNone:
      break;
  }
  return "";
}

void walk_through_arm(const PlanRequest& request, const kinematics::PathLimits& limits,
                      ExecutablePlan* plan, kinematics::JointPath* walked) {
  ExecutablePlan::Matrix targets(plan->size(), 4);
  Eigen::VectorXd t(plan->size());
  for (Eigen::Index i = 0; i < plan->size(); ++i) {
    targets.row(i) = to_base(request.origin, request.yaw, plan->waypoint(i)).transpose();
    t[i] = plan->time(i);
  }
  const kinematics::Joints joints = Eigen::Map<const kinematics::Joints>(request.joints.data());
  plan->arm = kinematics::check_path(joints, request.pose, t, targets, limits, walked);
}

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::kIdle:
      return "idle";
    case Phase::kAwaitingPlan:
      return "awaiting plan";
    case Phase::kReady:
      return "ready";
    case Phase::kTaring:
      return "taring";
    case Phase::kTouching:
      return "touching";
    case Phase::kRunning:
      return "running";
    case Phase::kSeating:
      return "seating";
    case Phase::kContinuing:
      return "continuing";
    case Phase::kRampDown:
      return "ramp down";
    case Phase::kFinishing:
      return "finishing";
    case Phase::kRecording:
      return "recording";
  }
  return "unknown";
}

TrialRunner::TrialRunner(const ControllerSettings& controller, const CommandLimits& limits,
                         const TrialSettings& trial, TrialIo& io)
    : controller_(controller), filter_(limits), settings_(trial), io_(io) {}

TrialRunner::~TrialRunner() {
  if (plan_) io_.retire_plan(plan_);
}

void TrialRunner::begin_trial(const RobotState& state) {
  trial_ = state.trial;
  campaign_ = state.campaign;
  record_ = TrialEvent{};
  record_.kind = TrialEvent::Kind::kBegin;
  record_.trial = trial_;
  record_.campaign = campaign_;
  record_.start_pose = state.pose;
  io_.event(record_);
  outcome_pending_ = true;
  force_.reset();
  continuations_ = 0;
  reflex_armed_ = true;
  outcome_ = fri::TrialOutcome::kNone;
  phase_time_ = 0;
  if (settings_.recording) {
    phase_ = Phase::kReady;  // no plan: straight to command mode
  } else {
    // Command mode begins where the tool holds now: the search frame's origin.
    io_.request_plan({trial_, 0, ToolVector::Zero(), state.pose, controller_.yaw_at(state.pose),
                      state.pose, state.joints});
    phase_ = Phase::kAwaitingPlan;
  }
}

ExecutablePlan* TrialRunner::take_plan(int continuation) {
  // A plan asked for by a trial that has ended (its prefetched continuation) is dropped here.
  while (ExecutablePlan* plan = io_.take_plan()) {
    if (plan->trial == trial_ && plan->continuation == continuation) return plan;
    io_.retire_plan(plan);
  }
  return nullptr;
}

void TrialRunner::start_plan(ExecutablePlan* plan) {
  if (plan_) io_.retire_plan(plan_);
  plan_ = plan;
  plan_checked_ = false;
  cursor_ = 0;
  plan_time_ = 0;
  // The next continuation is asked for now, from this plan's end: it is planned while this one
  // runs, so the robot does not hold, pressing, while a planner thinks, and what it is asked
  // for does not depend on how long planning took.
  if (continuations_ < settings_.max_continuations)
    io_.request_plan({trial_, continuations_ + 1, plan->end_pose(), controller_.origin(),
                      controller_.yaw(), measured_pose_, measured_joints_});
  if (record_.plans == 0) {
    record_.skill_id = plan->skill_id;
    record_.seed = plan->seed;
  }
  if (record_.plans < kMaxPlansPerTrial)
    record_.plan_ids[static_cast<std::size_t>(record_.plans)] = plan->plan_id;
  ++record_.plans;
}

void TrialRunner::finish(fri::TrialOutcome outcome, bool ramp) {
  outcome_ = outcome;
  record_.plan_time = plan_time_;
  phase_time_ = 0;
  phase_ = ramp ? Phase::kRampDown : Phase::kFinishing;
}

void TrialRunner::emit_outcome() {
  record_.kind = TrialEvent::Kind::kOutcome;
  record_.outcome = outcome_;
  record_.duration = trial_time_;
  io_.event(record_);
  outcome_pending_ = false;
  last_trial_ = trial_;
  last_campaign_ = campaign_;
}

void TrialRunner::succeed(const RobotState& state) {
  // Seated from the last trigger if the tool has not risen out since (seating, or the plan
  // resumed and dragged it in further).
  if (record_.triggers > 0 && !reflex_armed_ && record_.triggers <= kMaxRecordedTriggers)
    record_.trigger[static_cast<std::size_t>(record_.triggers - 1)].seated = true;
  record_.time_to_success = trial_time_;
  record_.found = true;
  record_.found_position = controller_.to_search(state.pose);
  finish(fri::TrialOutcome::kSuccess, true);
}

bool TrialRunner::leaves_envelope(const RobotState& state, const ToolVector& step, double dt) {
  const SafetyEnvelope& e = settings_.envelope;
  const Eigen::Vector3d p = state.pose.head<3>();
  if ((p.array() < e.box_min.array()).any() || (p.array() > e.box_max.array()).any()) {
    finish(fri::TrialOutcome::kOutsideWorkspace, true);
    return true;
  }
  if (dt > 0) {
    const double travel = step.head<3>().norm();
    speed_ += dt / (dt + SafetyEnvelope::kSpeedTimeConstant) * (travel / dt - speed_);
  }
  if (speed_ > e.max_tool_speed) {
    finish(fri::TrialOutcome::kSpeedLimit, true);
    return true;
  }
  const bool in_contact = state.wrench.head<3>().norm() > settings_.touch_force;
  if (!in_contact || state.wrench != unchanged_wrench_) {
    unchanged_wrench_ = state.wrench;
    unchanged_since_ = p;
    unchanged_samples_ = 0;
  } else if (++unchanged_samples_ >= e.frozen_sensor_samples &&
             (p - unchanged_since_).norm() >= e.frozen_travel) {
    finish(fri::TrialOutcome::kSensorFault, true);
    return true;
  }
  return false;
}

bool TrialRunner::plan_leaves_envelope(const ExecutablePlan& plan) {
  const SafetyEnvelope& e = settings_.envelope;
  const double max_speed = settings_.dry_run.enabled
                               ? std::min(e.max_tool_speed, settings_.dry_run.max_speed)
                               : e.max_tool_speed;
  const auto refuse = [&](Eigen::Index i, EnvelopeLimit limit, double value, double bound,
                          int joint = -1) {
    record_.refusal = {record_.plans - 1, i, limit, value, bound, joint};
    const bool speed = limit == EnvelopeLimit::kToolSpeed || limit == EnvelopeLimit::kJointSpeed;
    finish(speed ? fri::TrialOutcome::kSpeedLimit : fri::TrialOutcome::kOutsideWorkspace, true);
    return true;
  };
  // Bounded work: the plan's hull vertices, not every waypoint (the hull is found off this
  // thread, when the plan is built); the earliest of them past a limit is named.
  for (const Eigen::Index i : plan.hull()) {
    const ToolVector base = controller_.to_base(plan.waypoint(i));
    if (base[0] < e.box_min[0]) return refuse(i, EnvelopeLimit::kXMin, base[0], e.box_min[0]);
    if (base[0] > e.box_max[0]) return refuse(i, EnvelopeLimit::kXMax, base[0], e.box_max[0]);
    if (base[1] < e.box_min[1]) return refuse(i, EnvelopeLimit::kYMin, base[1], e.box_min[1]);
    if (base[1] > e.box_max[1]) return refuse(i, EnvelopeLimit::kYMax, base[1], e.box_max[1]);
  }
  if (plan.max_speed() > max_speed)
    return refuse(plan.fastest_waypoint(), EnvelopeLimit::kToolSpeed, plan.max_speed(), max_speed);
  const kinematics::PathVerdict& arm = plan.arm;
  const EnvelopeLimit arm_limit =
      arm.limit == kinematics::PathLimit::kJointRange    ? EnvelopeLimit::kJointRange
      : arm.limit == kinematics::PathLimit::kJointSpeed  ? EnvelopeLimit::kJointSpeed
      : arm.limit == kinematics::PathLimit::kSingularity ? EnvelopeLimit::kSingularMargin
      : arm.limit == kinematics::PathLimit::kUnreachable ? EnvelopeLimit::kReach
                                                         : EnvelopeLimit::kNone;
  if (arm_limit != EnvelopeLimit::kNone)
    return refuse(arm.waypoint, arm_limit, arm.value, arm.bound, arm.joint);
  return false;
}

bool TrialRunner::watch(const RobotState& state, double dt) {
  const ToolVector step = state.pose - last_pose_;
  if (state.fri_state == fri::State::kCommand && leaves_envelope(state, step, dt)) return true;
  // Bookkeeping for the record.
  record_.path_covered += std::hypot(step[0], step[1], kRotationLength * step[3]);
  last_pose_ = state.pose;

  if (state.fri_state != fri::State::kCommand) {
    // The controller's own reason, as it reports it: a link fault or a refused command.
    record_.controller_error = state.error;
    const auto error = static_cast<fri::ControllerFault>(state.error);
    const bool link = error == fri::ControllerFault::kLinkQuality ||
                      error == fri::ControllerFault::kAnswersLost ||
                      (state.error == 0 && state.quality < settings_.min_link_quality);
    finish(link ? fri::TrialOutcome::kLinkQuality : fri::TrialOutcome::kControllerFault, false);
    return true;
  }
  // Taring, the robot holds still in free space and the reading is not yet tared: the force
  // and deviation monitors start with the touch (the link, the timeout and a stop do not wait).
  const bool taring = phase_ == Phase::kTaring;
  // Success: seated to the depth below the surface found at the start, and stayed there. A dry
  // run never seats (it runs in the air; a start over the hole is no found hole).
  const bool seated = !taring && !settings_.dry_run.enabled && phase_ != Phase::kTouching &&
                      contact_z_ - state.pose[2] >= settings_.success_depth;
  deep_time_ = seated ? deep_time_ + dt : 0;
  // Past the engagement depth a force over the limit is the part landing on the bore's bottom:
  // the hole holds it, so that is a success too. The ramp takes the force off at once.
  // In a dry run's air (lifted clear of the surface), any force is the plan meeting something.
  const bool in_the_air =
      settings_.dry_run.enabled && phase_ == Phase::kRunning && lifted_ >= settings_.dry_run.height;
  const double force_limit = in_the_air
                                 ? std::min(settings_.force_limit, settings_.dry_run.contact_force)
                                 : settings_.force_limit;
  const bool over_force = !taring && force_.filtered() > force_limit;
  if (deep_time_ >= settings_.success_hold || (seated && over_force)) {
    succeed(state);
    return true;
  }
  if (over_force) {
    finish(fri::TrialOutcome::kForceLimit, true);
    return true;
  }
  const double deviation = (last_command_.setpoint.head<2>() - state.pose.head<2>()).norm();
  deviation_time_ = !taring && deviation > settings_.deviation_limit ? deviation_time_ + dt : 0;
  if (deviation_time_ > settings_.deviation_time) {
    finish(fri::TrialOutcome::kDeviation, true);
    return true;
  }
  bad_link_time_ = state.quality < settings_.min_link_quality ? bad_link_time_ + dt : 0;
  if (bad_link_time_ > settings_.link_grace) {
    finish(fri::TrialOutcome::kLinkQuality, true);
    return true;
  }
  if (trial_time_ > settings_.trial_timeout) {
    finish(fri::TrialOutcome::kTimeout, true);
    return true;
  }
  if (stop_requested_) {
    finish(fri::TrialOutcome::kStopped, true);
    return true;
  }
  return false;
}

ImpedanceCommand TrialRunner::running_command(double dt) {
  const DryRunSettings& dry = settings_.dry_run;
  // A dry run lifts off the surface (at the touch's speed) before the plan moves.
  const bool lifting = dry.enabled && lifted_ < dry.height;
  if (lifting) {
    lifted_ = std::min(dry.height, lifted_ + settings_.touch_speed * dt);
  } else {
    plan_time_ += dt;
  }
  const ExecutablePlan::Sample sample = plan_->sample(plan_time_, cursor_);
  ImpedanceCommand c = controller_.command(sample, plan_->pressing());
  if (dry.enabled) {  // held up as stiffly as a hold holds (the press's spring would sag)
    c.setpoint[2] = contact_z_ + lifted_;
    c.stiffness[2] = controller_.settings().stiffness_along;
    c.wrench.setZero();
  }
  return c;
}

ImpedanceCommand TrialRunner::touching_command(const RobotState& state) {
  // Straight down from the start, stiff along z, held in the plane.
  ImpedanceCommand c = hold_command(controller_.origin(), controller_.settings());
  c.setpoint[2] = start_z_ - settings_.touch_speed * phase_time_;
  c.stiffness[2] = settings_.touch_stiffness;
  if (state.wrench[2] >= settings_.touch_force) {
    // A surface deeper below the start than the engagement depth is a bore's bottom: the start
    // lay over the hole and the tool went in. The start then stands for the surface.
    const bool in_a_hole = start_z_ - state.pose[2] >= settings_.success_depth;
    contact_z_ = in_a_hole ? start_z_ : state.pose[2];
    record_.contact_height = contact_z_;
    controller_.set_contact_height(contact_z_);
    phase_ = Phase::kRunning;
    phase_time_ = 0;
  } else if (start_z_ - state.pose[2] > settings_.touch_travel) {
    finish(fri::TrialOutcome::kNoContact, true);
  }
  return c;
}

bool TrialRunner::reflex_triggers(const RobotState& state) {
  const ReflexSettings& reflex = settings_.reflex;
  if (!reflex.enabled || settings_.dry_run.enabled) return false;
  const double depth = contact_z_ - state.pose[2];
  // Armed again once the tool is back near the surface: a dip it could not seat into does not
  // trigger again while the plan drags it out.
  if (depth < 0.5 * reflex.trigger_depth) reflex_armed_ = true;
  if (!reflex_armed_ || depth < reflex.trigger_depth) return false;
  begin_seating(state);
  return true;
}

void TrialRunner::begin_seating(const RobotState& state) {
  const ReflexSettings& reflex = settings_.reflex;
  if (record_.triggers < kMaxRecordedTriggers) {
    record_.trigger[static_cast<std::size_t>(record_.triggers)] = {
        trial_time_, contact_z_ - state.pose[2], false, controller_.to_search(state.pose)};
  }
  ++record_.triggers;
  reflex_armed_ = false;
  risen_time_ = 0;
  phase_ = Phase::kSeating;
  phase_time_ = 0;
  // Where the tool is, not where the plan was: the setpoint leads the tool by its lag, and
  // would pull it over the hole. Compliant in the plane, so the chamfer's slope centres it.
  ImpedanceCommand c = last_command_;
  c.setpoint.head<2>() = state.pose.head<2>();
  c.setpoint[3] = state.pose[3];
  if (reflex.press_force > 0) c.setpoint[2] = contact_z_ - reflex.press_force / c.stiffness[2];
  c.stiffness[0] = c.stiffness[1] = reflex.lateral_stiffness;
  c.wrench.setZero();
  seating_command_ = c;
}

bool TrialRunner::seating_ends(const RobotState& state, double dt) {
  const ReflexSettings& reflex = settings_.reflex;
  const double depth = contact_z_ - state.pose[2];
  risen_time_ = depth < 0.5 * reflex.trigger_depth ? risen_time_ + dt : 0;
  return phase_time_ > reflex.seat_time || risen_time_ > reflex.rise_time;
}

void TrialRunner::connection_lost() {
  if (phase_ == Phase::kIdle) return;
  if (outcome_pending_) {
    if (outcome_ == fri::TrialOutcome::kNone || phase_ != Phase::kFinishing)
      outcome_ = fri::TrialOutcome::kLinkQuality;
    emit_outcome();
  }
  last_trial_ = trial_;
  last_campaign_ = campaign_;
  phase_ = Phase::kIdle;
}

ToolVector TrialRunner::recorded_wrench(const RobotState& state) {
  // The mean over the recording period: decimation with its anti-aliasing, so that a sample is
  // not one cycle's reading of a contact's chatter.
  const ToolVector mean =
      wrench_count_ > 0 ? ToolVector(wrench_sum_ / wrench_count_) : state.wrench;
  wrench_sum_.setZero();
  wrench_count_ = 0;
  return mean;
}

// ---- the phases: each answers one cycle's state with a command and the KRL handshake ----

TrialRunner::Answer TrialRunner::hold(const RobotState& state, fri::RemoteState remote) const {
  return {hold_command(state.commanded, controller_.settings()), remote};
}

TrialRunner::Answer TrialRunner::idle(const RobotState& state) {
  filter_.reset(state.commanded);
  Answer held = hold(state, fri::RemoteState::kIdle);
  // An earlier run of the remote started it: hold still and end it.
  held.orphaned = state.program == fri::ProgramState::kTrialRunning ||
                  (state.program == fri::ProgramState::kTrialReady &&
                   state.trial == interrupted_trial_ && state.campaign == interrupted_campaign_);
  if (!held.orphaned && !stop_requested_ && state.program == fri::ProgramState::kTrialReady &&
      (state.trial != last_trial_ || state.campaign != last_campaign_)) {
    begin_trial(state);
  }
  return held;
}

TrialRunner::Answer TrialRunner::awaiting_plan(const RobotState& state) {
  filter_.reset(state.commanded);
  if (ExecutablePlan* plan = take_plan(0)) {
    start_plan(plan);
    phase_ = Phase::kReady;
  } else if (io_.planner_gave_up(trial_) || stop_requested_ ||
             state.program != fri::ProgramState::kTrialReady) {
    outcome_ =
        stop_requested_ ? fri::TrialOutcome::kStopped : fri::TrialOutcome::kPlannerUnavailable;
    phase_ = Phase::kFinishing;
  }
  return hold(state, fri::RemoteState::kIdle);
}

TrialRunner::Answer TrialRunner::ready(const RobotState& state) {
  filter_.reset(state.commanded);
  if (state.fri_state == fri::State::kCommand) {
    // The search frame is where the tool is now; the first command is what it holds.
    controller_.set_origin(state.pose);
    start_z_ = contact_z_ = state.pose[2];
    last_pose_ = state.pose;
    trial_time_ = 0;
    deep_time_ = deviation_time_ = bad_link_time_ = speed_ = 0;
    unchanged_samples_ = 0;
    unchanged_wrench_ = state.wrench;
    unchanged_since_ = state.pose.head<3>();
    next_recording_ = 0;
    lifted_ = 0;
    tare_.setZero();
    tare_sum_.setZero();
    tare_squares_.setZero();
    tare_samples_ = 0;
    tare_from_ = state.pose.head<3>();
    tare_window_time_ = 0;
    phase_ = settings_.recording      ? Phase::kRecording
             : settings_.tare.enabled ? Phase::kTaring
                                      : Phase::kTouching;
    phase_time_ = 0;
  } else if (stop_requested_) {
    outcome_ = fri::TrialOutcome::kStopped;
    phase_ = Phase::kFinishing;
  }
  return hold(state, fri::RemoteState::kReady);
}

TrialRunner::Answer TrialRunner::taring(const RobotState& state) {
  const TareSettings& tare = settings_.tare;
  Answer held = hold(state, fri::RemoteState::kRunning);
  held.command.setpoint = controller_.origin();  // still, where command mode began
  tare_sum_ += state.wrench;
  tare_squares_ += state.wrench.cwiseProduct(state.wrench);
  ++tare_samples_;
  tare_window_time_ = phase_time_;
  if (tare_window_time_ < tare.window) return held;
  const double n = tare_samples_;
  const ToolVector mean = tare_sum_ / n;
  const double noise = std::sqrt(std::max(
      0.0, (tare_squares_.head<3>() / n - mean.head<3>().cwiseProduct(mean.head<3>())).maxCoeff()));
  const bool still = (state.pose.head<3>() - tare_from_).norm() <= tare.max_motion;
  if (noise <= tare.max_noise && still) {
    // The offset in the sensor's frame: the reading arrives in base axes, turned by rz.
    tare_ << turned(mean.head<2>(), -state.pose[3]), mean[2], mean[3];
    record_.tared = true;
    record_.tare = tare_;
    force_.reset();  // the untared readings of the window are not the trial's force
    record_.max_force = 0;
    phase_ = Phase::kTouching;
    phase_time_ = 0;
  } else if (trial_time_ >= tare.patience) {
    finish(fri::TrialOutcome::kSensorFault, true);
  } else {  // not steady yet: another window
    tare_sum_.setZero();
    tare_squares_.setZero();
    tare_samples_ = 0;
    tare_from_ = state.pose.head<3>();
    phase_time_ = 0;
  }
  return held;
}

TrialRunner::Answer TrialRunner::searching(const RobotState& state, double dt) {
  trial_time_ += dt;
  if (watch(state, dt)) {  // a monitor ended the trial: hold what was last sent
    if (state.fri_state != fri::State::kCommand) return hold(state, fri::RemoteState::kRunning);
    return {last_command_, fri::RemoteState::kRunning};
  }
  switch (phase_) {
    case Phase::kTaring:
      return taring(state);
    case Phase::kTouching:
      return {touching_command(state), fri::RemoteState::kRunning};
    case Phase::kContinuing:
      return continuing();
    case Phase::kSeating:
      if (!seating_ends(state, dt)) return {seating_command_, fri::RemoteState::kRunning};
      phase_ = Phase::kRunning;  // not seated: the plan goes on where it paused
      phase_time_ = 0;
      return running(dt);
    default:
      if (reflex_triggers(state)) return {seating_command_, fri::RemoteState::kRunning};
      return running(dt);
  }
}

TrialRunner::Answer TrialRunner::running(double dt) {
  if (!plan_checked_) {  // the search frame is set: where the plan would take the tool is known
    plan_checked_ = true;
    if (plan_leaves_envelope(*plan_)) return {last_command_, fri::RemoteState::kRunning};
  }
  const ImpedanceCommand command = running_command(dt);
  if (plan_time_ > plan_->duration() + settings_.plan_end_settle) {
    if (continuations_ < settings_.max_continuations) {
      ++continuations_;  // asked for when this plan started
      phase_ = Phase::kContinuing;
    } else {
      finish(settings_.dry_run.enabled ? fri::TrialOutcome::kDryRun
                                       : fri::TrialOutcome::kPlanExhausted,
             true);
    }
  }
  return {command, fri::RemoteState::kRunning};
}

TrialRunner::Answer TrialRunner::continuing() {
  // Hold, still pressing, until the next plan comes.
  if (ExecutablePlan* plan = take_plan(continuations_)) {
    start_plan(plan);
    phase_ = Phase::kRunning;
  } else if (io_.planner_gave_up(trial_)) {
    finish(fri::TrialOutcome::kPlanExhausted, true);
  }
  return {last_command_, fri::RemoteState::kRunning};
}

TrialRunner::Answer TrialRunner::ramping_down(const RobotState& state, double dt) {
  trial_time_ += dt;
  if (state.fri_state != fri::State::kCommand) {
    phase_ = Phase::kFinishing;
    return hold(state, fri::RemoteState::kRunning);
  }
  // Fade the wrench out and let the setpoint settle on the tool.
  const double left = std::max(0.0, 1.0 - phase_time_ / settings_.ramp_time);
  ImpedanceCommand command = last_command_;
  command.wrench = last_command_.wrench * left;
  command.setpoint = state.pose;
  if (left == 0) phase_ = Phase::kFinishing;
  return {command, fri::RemoteState::kRunning};
}

TrialRunner::Answer TrialRunner::finishing(const RobotState& state) {
  if (state.fri_state == fri::State::kCommand) {
    ImpedanceCommand command = last_command_;
    command.setpoint = filter_.last_setpoint();  // where the ramp left it
    command.wrench.setZero();
    return {command, fri::RemoteState::kDone};
  }
  filter_.reset(state.commanded);
  // The controller is back in monitor mode: the trial is over.
  if (outcome_pending_) emit_outcome();
  const bool same_trial_offered =
      state.program == fri::ProgramState::kTrialReady && state.trial == trial_;
  if (state.program != fri::ProgramState::kTrialRunning && !same_trial_offered)
    phase_ = Phase::kIdle;
  return hold(state, fri::RemoteState::kDone);
}

TrialRunner::Answer TrialRunner::recording(const RobotState& state, double dt) {
  trial_time_ += dt;
  Answer held = hold(state, fri::RemoteState::kRunning);
  if (state.fri_state != fri::State::kCommand) {
    io_.record({trial_, trial_time_, state.pose, recorded_wrench(state), true});
    outcome_ = fri::TrialOutcome::kSuccess;
    phase_ = Phase::kFinishing;
    return held;
  }
  // Gravity compensation: as little stiffness as the controller takes; the setpoint follows
  // the tool so that nothing pulls it.
  held.command.setpoint = state.pose;
  held.command.stiffness = ToolVector::Constant(0.01);
  held.command.wrench.setZero();
  if (trial_time_ >= next_recording_) {
    io_.record({trial_, trial_time_, state.pose, recorded_wrench(state), false});
    next_recording_ += settings_.recording_period;
  }
  return held;
}

TrialRunner::Answer TrialRunner::answer(const RobotState& state, double dt) {
  switch (phase_) {
    case Phase::kIdle:
      return idle(state);
    case Phase::kAwaitingPlan:
      return awaiting_plan(state);
    case Phase::kReady:
      return ready(state);
    case Phase::kTaring:
    case Phase::kTouching:
    case Phase::kRunning:
    case Phase::kSeating:
    case Phase::kContinuing:
      return searching(state, dt);
    case Phase::kRampDown:
      return ramping_down(state, dt);
    case Phase::kFinishing:
      return finishing(state);
    case Phase::kRecording:
      return recording(state, dt);
  }
  return hold(state, fri::RemoteState::kIdle);
}

CycleAnswer TrialRunner::cycle(const RobotState& measured, double dt) {
  phase_time_ += dt;
  measured_pose_ = measured.pose;
  measured_joints_ = measured.joints;
  // Every reading of a trial is tared (zero until its tare is taken).
  RobotState state = measured;
  state.wrench.head<2>() -= turned(tare_.head<2>(), measured.pose[3]);
  state.wrench[2] -= tare_[2];
  state.wrench[3] -= tare_[3];
  const bool commanding = state.fri_state == fri::State::kCommand;
  if (commanding) {
    wrench_sum_ += state.wrench;
    ++wrench_count_;
    // The trial's peak force, over all of its command mode (as seek-sim counts it); the force
    // limit watches the same low-passed force. A sample weighs one sample period, also after
    // samples the link lost: stretched over the gap, one reading of a contact's chatter would
    // stand for all of them (and, after a 20-period gap, raise the peak by 15 N).
    if (outcome_pending_ && phase_ != Phase::kRecording && phase_ != Phase::kTaring) {
      force_.add(state.wrench.head<3>().norm(), state.sample_period > 0 ? state.sample_period : dt);
      record_.max_force = force_.peak();
    }
  }
  Answer a = answer(state, dt);

  const bool in_search = phase_ == Phase::kTaring || phase_ == Phase::kTouching ||
                         phase_ == Phase::kRunning || phase_ == Phase::kSeating ||
                         phase_ == Phase::kContinuing;
  // The rate limit counts from the setpoint the controller holds, not the last one sent: after
  // answers it missed (bridged by holding or extrapolating) the two differ, and a step from the
  // agent's own would be a jump to the controller.
  if (commanding) filter_.reset(state.commanded);
  if (!filter_.apply(a.command) && in_search) finish(fri::TrialOutcome::kControllerFault, true);
  if (in_search) last_command_ = a.command;
  if (settings_.trace && commanding && (in_search || phase_ == Phase::kRampDown)) {
    if (trial_time_ >= next_recording_) {
      io_.record({trial_, trial_time_, state.pose, recorded_wrench(state), false,
                  a.command.setpoint, a.command.wrench, phase_, state.quality});
      next_recording_ += settings_.recording_period;
    }
  }
  if (a.orphaned) {
    return {a.command, {fri::RemoteState::kDone, state.trial, fri::TrialOutcome::kInterrupted}};
  }
  const bool stopping = stop_requested_ && phase_ == Phase::kIdle;
  return {a.command, {stopping ? fri::RemoteState::kStop : a.remote, trial_, outcome_}};
}

}  // namespace seek::control
