#include "services/records/outcome_classes.h"

namespace seek::records {

OutcomeClass outcome_class(fri::TrialOutcome outcome) {
  switch (outcome) {
    case fri::TrialOutcome::kSuccess:
      return OutcomeClass::kSuccess;
    case fri::TrialOutcome::kPlanExhausted:
    case fri::TrialOutcome::kForceLimit:
    case fri::TrialOutcome::kDeviation:
    case fri::TrialOutcome::kTimeout:
    case fri::TrialOutcome::kNoContact:
      return OutcomeClass::kSearchFailure;
    case fri::TrialOutcome::kNone:
    case fri::TrialOutcome::kLinkQuality:
    case fri::TrialOutcome::kPlannerUnavailable:
    case fri::TrialOutcome::kStopped:
    case fri::TrialOutcome::kControllerFault:
    case fri::TrialOutcome::kInterrupted:
    case fri::TrialOutcome::kSpeedLimit:
    case fri::TrialOutcome::kOutsideWorkspace:
    case fri::TrialOutcome::kSensorFault:
    case fri::TrialOutcome::kDryRun:
      return OutcomeClass::kEnded;
  }
  return OutcomeClass::kEnded;
}

const char* operator_advice(fri::TrialOutcome outcome) {
  switch (outcome) {
    case fri::TrialOutcome::kSuccess:
      return "Seated to the engagement depth and held there. Nothing to do.";
    case fri::TrialOutcome::kPlanExhausted:
      return "Every plan and continuation ran out without the hole. A search result: if most "
             "trials end so, the fixture is off the skill's distribution (refine the skill, "
             "or teach it again on this cell).";
    case fri::TrialOutcome::kForceLimit:
      return "The low-passed contact force passed trial.force_limit; the agent ramped to a hold. "
             "Check for a collision or a jammed part before the next trial; a bias that drifts "
             "ends trials so too (tare the sensor).";
    case fri::TrialOutcome::kDeviation:
      return "The tool stayed too far from its setpoint (trial.deviation_limit): it is caught on "
             "something, or the stiffness is too low for the friction. Look at the fixture.";
    case fri::TrialOutcome::kTimeout:
      return "The trial ran longer than trial.trial_timeout in command mode.";
    case fri::TrialOutcome::kNoContact:
      return "No surface within trial.touch_travel below the start: the fixture is not where "
             "the program starts the tool. Check the start pose and the fixture.";
    case fri::TrialOutcome::kLinkQuality:
      return "The FRI link's quality fell below what the trial allows, or the controller dropped "
             "command mode for it. Check the network (a dedicated interface, nothing else on "
             "it) and the agent's --fri-trace for stalls.";
    case fri::TrialOutcome::kPlannerUnavailable:
      return "No plan came within planner_patience: seek-planner is down or unreachable "
             "(seekctl health --server HOST:PORT). The robot never left its hold.";
    case fri::TrialOutcome::kStopped:
      return "The operator stopped the agent (SIGINT or SIGTERM); the trial ramped to a hold.";
    case fri::TrialOutcome::kControllerFault:
      return "The KRC left command mode on its own (the journal keeps its error code): read the "
             "KRC's message window before the next trial.";
    case fri::TrialOutcome::kInterrupted:
      return "The agent restarted during the trial and ended it on its return: look at why it "
             "stopped (its log, or the system's).";
    case fri::TrialOutcome::kSpeedLimit:
      return "The measured tool moved faster than envelope.max_tool_speed, or its measured pose "
             "jumped: check the robot's kinematics and encoders, and what hit the tool. If the "
             "record has a plan_refusal, a plan asked for more before it ran and nothing moved "
             "along it (the tool's speed, or arm.speed_share of a joint's axis speed): plan "
             "slower (the skill's speed) or raise the limit if the cell allows.";
    case fri::TrialOutcome::kOutsideWorkspace:
      return "The measured tool left the cell's workspace box (envelope.*_min, *_max), or a "
             "plan would have, or would have taken the arm within arm.joint_margin of a joint's "
             "range, near a singularity or out of reach (the record's plan_refusal names the "
             "waypoint, the limit and the joint; nothing moved along it): check the box against "
             "the fixture, the arm's posture at the start (a turned A7 leaves a 3-D skill's "
             "turns less room), and the plan (seekctl plot plan).";
    case fri::TrialOutcome::kSensorFault:
      return "The force/torque reading stopped changing while the tool slid in contact (a frozen "
             "sensor, blind to the force limit), or would not hold steady for the tare before "
             "the touch (tare.max_noise: vibration, a loose cable, a tool still swinging). Check "
             "the sensor's cable and its driver before any further contact.";
    case fri::TrialOutcome::kDryRun:
      return "The plan ran dry_run.height above the touched surface, without pressing, at the "
             "dry run's speed limit, and ended (seek-agent --dry-run). Not a search: no "
             "statistic counts it. Next on the first day: a contact trial in T1 at a low force "
             "limit.";
    case fri::TrialOutcome::kNone:
      break;
  }
  return "No outcome: the trial did not end.";
}

const char* to_string(OutcomeClass c) {
  switch (c) {
    case OutcomeClass::kSuccess:
      return "success";
    case OutcomeClass::kSearchFailure:
      return "failure";
    case OutcomeClass::kEnded:
      return "ended";
  }
  return "ended";
}

bool counts_in_statistics(std::string_view outcome) {
  return outcome != fri::to_string(fri::TrialOutcome::kDryRun);
}

std::string statistics_condition() {
  return std::string("outcome <> '") + fri::to_string(fri::TrialOutcome::kDryRun) + "'";
}

std::vector<fri::TrialOutcome> trial_outcomes() {
  std::vector<fri::TrialOutcome> outcomes;
  for (int i = static_cast<int>(fri::TrialOutcome::kSuccess);
       i <= static_cast<int>(fri::kLastTrialOutcome); ++i)
    outcomes.push_back(static_cast<fri::TrialOutcome>(i));
  return outcomes;
}

std::vector<std::pair<std::string, OutcomeClass>> outcome_classes() {
  std::vector<std::pair<std::string, OutcomeClass>> table;
  for (const fri::TrialOutcome outcome : trial_outcomes())
    table.emplace_back(fri::to_string(outcome), outcome_class(outcome));
  return table;
}

}  // namespace seek::records
