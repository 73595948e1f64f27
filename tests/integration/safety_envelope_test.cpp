// The cell's safety envelope against the in-process controller and physics, one sensor fault
// at a time: each states what the agent must do and asserts it. The plan slides the tool over
// the flat fixture, 30 mm from the hole, so that nothing but the fault ends it early.

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <numbers>
#include <optional>

#include "robot_agent/control/trial_runner.h"
#include "services/sim/krc.h"
#include "tests/support/control_loop.h"

namespace seek::control {
namespace {

using testing::ControlLoop;
using testing::straight_plan;

sim::CampaignOptions away_from_the_hole() {
  sim::CampaignOptions c;
  c.trials = 1;
  c.start_centre = {-0.03, 0};
  c.start_radius = 0;
  return c;
}

TrialSettings one_plan() {
  TrialSettings s;
  s.max_continuations = 0;
  return s;
}

struct Ending {
  fri::TrialOutcome outcome;
  double max_force;
  bool ramped_to_monitor;  // the agent ended it, and the controller is back in monitor mode
};

// A trial of a 12 mm plan over 4 s with `fault` applied to every measurement in command mode.
Ending run(const std::function<void(RobotState&, const ControlLoop&)>& fault,
           TrialSettings settings = one_plan()) {
  ControlLoop loop(away_from_the_hole(), settings);
  auto plan = straight_plan(ToolVector(0.012, 0, 0, 0), 4.0);
  loop.io.offer(plan.get());
  loop.sensor = [&](RobotState& s) {
    if (s.fri_state == fri::State::kCommand) fault(s, loop);
  };
  EXPECT_TRUE(loop.run_trial(20000));
  const TrialEvent* outcome = loop.io.outcome();
  for (int i = 0; i < 500; ++i) loop.cycle();
  EXPECT_EQ(loop.cell.warnings(), 0);
  return {outcome->outcome, outcome->max_force, loop.krc.state() == fri::State::kMonitor};
}

bool running(const ControlLoop& loop) { return loop.runner.phase() == Phase::kRunning; }

TEST(SafetyEnvelope, WithoutAFaultThePlanRunsOut) {
  const Ending r = run([](RobotState&, const ControlLoop&) {});
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kPlanExhausted);
}

// One sample of 120 N: the 30 Hz low-pass moves by a sixth of it, below the 80 N limit. The
// trial goes on (a contact's chatter is no reason to stop).
TEST(SafetyEnvelope, AOneSampleForceSpikeIsRiddenThrough) {
  int samples = 0;
  const Ending r = run([&](RobotState& s, const ControlLoop& loop) {
    if (running(loop) && ++samples == 500) s.wrench[2] = 120;
  });
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kPlanExhausted);
  EXPECT_LT(r.max_force, TrialSettings{}.force_limit);
}

// 30 ms of 120 N is a real blow: the force limit ends the trial with the ramp.
TEST(SafetyEnvelope, ASustainedForceSpikeEndsTheTrialAtTheForceLimit) {
  int samples = 0;
  const Ending r = run([&](RobotState& s, const ControlLoop& loop) {
    if (running(loop) && ++samples >= 500 && samples < 530) s.wrench[2] = 120;
  });
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kForceLimit);
  EXPECT_TRUE(r.ramped_to_monitor);
}

// A bias growing 40 N/s from the plan's start: the force limit stops the trial before the
// reading reaches the KRC's own 150 N.
TEST(SafetyEnvelope, ADriftingBiasEndsTheTrialAtTheForceLimitBeforeTheKrcs) {
  int samples = 0;
  const Ending r = run([&](RobotState& s, const ControlLoop& loop) {
    if (running(loop) || samples > 0) s.wrench[2] += 40.0 * 0.001 * ++samples;
  });
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kForceLimit);
  EXPECT_LT(r.max_force, sim::KrcLimits{}.max_force);
  EXPECT_TRUE(r.ramped_to_monitor);
}

// The reading stops changing while the tool slides on: a frozen sensor, so the force limit
// is blind. The agent stops.
TEST(SafetyEnvelope, AFrozenSensorEndsTheTrial) {
  int samples = 0;
  ToolVector frozen = ToolVector::Zero();
  const Ending r = run([&](RobotState& s, const ControlLoop& loop) {
    if (!running(loop) && samples == 0) return;
    if (++samples == 1000) frozen = s.wrench;
    if (samples >= 1000) s.wrench = frozen;
  });
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kSensorFault);
  EXPECT_TRUE(r.ramped_to_monitor);
}

// The measured pose jumps 5 mm in one sample (an encoder or kinematics fault): the speed
// limit ends the trial at once.
TEST(SafetyEnvelope, AMeasuredPoseThatJumpsEndsTheTrialAtTheSpeedLimit) {
  int samples = 0;
  const Ending r = run([&](RobotState& s, const ControlLoop& loop) {
    if (running(loop) && ++samples >= 1000) s.pose[1] += 0.005;
  });
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kSpeedLimit);
  EXPECT_TRUE(r.ramped_to_monitor);
}

// The plan stays 8 mm inside the box, but the measured tool creeps 10 mm/s further along x (a
// kinematics or calibration fault): leaving the box ends the trial.
TEST(SafetyEnvelope, TheMeasuredToolLeavingTheWorkspaceBoxEndsTheTrial) {
  TrialSettings settings = one_plan();
  settings.envelope.box_max.x() = -0.03 + 0.020;
  int samples = 0;
  const Ending r = run(
      [&](RobotState& s, const ControlLoop& loop) {
        if (running(loop) || samples > 0) s.pose[0] += 0.010 * 0.001 * ++samples;
      },
      settings);
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kOutsideWorkspace);
  EXPECT_TRUE(r.ramped_to_monitor);
}

struct Refused {
  fri::TrialOutcome outcome;
  PlanRefusal refusal;
  double travel;  // m the tool moved in the plane from where the plan began
};

Refused refused(std::unique_ptr<ExecutablePlan> plan, const TrialSettings& settings,
                std::optional<kinematics::PathLimits> arm = std::nullopt) {
  ControlLoop loop(away_from_the_hole(), settings);
  loop.io.arm = arm;
  loop.io.offer(plan.get());
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  double travel = 0;
  bool began = false;
  loop.sensor = [&](RobotState& s) {
    if (loop.runner.phase() != Phase::kRunning && !began) return;
    if (!began) from = s.pose.head<2>();
    began = true;
    travel = std::max(travel, (s.pose.head<2>() - from).norm());
  };
  EXPECT_TRUE(loop.run_trial(20000));
  const TrialEvent* e = loop.io.outcome();
  return {e->outcome, e->refusal, travel};
}

// The plan would take the tool 12 mm along x; the box allows 5. It is refused before the tool
// moves along it, naming its outermost waypoint past envelope.x_max (waypoints every 10 ms over
// 4 s: the line's hull is its ends, 0 and 400).
TEST(SafetyEnvelope, APlanThatWouldLeaveTheWorkspaceBoxIsRefusedBeforeItRuns) {
  TrialSettings settings = one_plan();
  settings.envelope.box_max.x() = -0.03 + 0.005;
  const Refused r = refused(straight_plan(ToolVector(0.012, 0, 0, 0), 4.0), settings);
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kOutsideWorkspace);
  EXPECT_EQ(r.refusal.plan, 0);
  EXPECT_EQ(r.refusal.limit, EnvelopeLimit::kXMax);
  EXPECT_STREQ(config_key(r.refusal.limit), "envelope.x_max");
  EXPECT_EQ(r.refusal.waypoint, 400);
  EXPECT_DOUBLE_EQ(r.refusal.bound, -0.03 + 0.005);
  EXPECT_GT(r.refusal.value, r.refusal.bound);
  EXPECT_LT(r.travel, 0.0005);
}

// 12 mm in 50 ms is 240 mm/s, past the 200 mm/s the cell allows (T1 allows 250): refused,
// naming its fastest step.
TEST(SafetyEnvelope, APlanFasterThanTheToolSpeedLimitIsRefusedBeforeItRuns) {
  const Refused r = refused(straight_plan(ToolVector(0.012, 0, 0, 0), 0.05), one_plan());
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kSpeedLimit);
  EXPECT_EQ(r.refusal.limit, EnvelopeLimit::kToolSpeed);
  EXPECT_GE(r.refusal.waypoint, 1);  // every step is as fast (to rounding): one of them
  EXPECT_LE(r.refusal.waypoint, 5);
  EXPECT_NEAR(r.refusal.value, 0.24, 1e-6);
  EXPECT_LT(r.travel, 0.0005);
}

// The plan turns the tool 3.5 rad about z over 35 s. The arm seek-sim reports (an LWR4+,
// services/sim/arm.h) turns A7 the other way with it, past its 170 deg range less the 5 deg
// margin: walked through the arm from the joints of its request, as the plan client does, the
// plan is refused before the tool moves along it, naming A7 and the first waypoint past it.
TEST(SafetyEnvelope, APlanThatWouldTakeAJointPastItsRangeIsRefusedBeforeItRuns) {
  const Refused r =
      refused(straight_plan(ToolVector(0, 0, 0, 3.5), 35.0), one_plan(), kinematics::PathLimits{});
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kOutsideWorkspace);
  EXPECT_EQ(r.refusal.limit, EnvelopeLimit::kJointRange);
  EXPECT_STREQ(config_key(r.refusal.limit), "arm.joint_margin");
  EXPECT_EQ(r.refusal.joint, 6);
  EXPECT_DOUBLE_EQ(std::abs(r.refusal.bound), 165 * std::numbers::pi / 180);
  // Waypoints every 10 ms, 0.001 rad apart: the turn at the refusal is past 165 deg (A1, A3 and
  // A5 take some of it) and short of 3.5 rad.
  EXPECT_GT(static_cast<double>(r.refusal.waypoint) * 0.001, 165 * std::numbers::pi / 180);
  EXPECT_LT(r.refusal.waypoint, 3500);
  EXPECT_LT(r.travel, 0.0005);
}

// The same turn with the walk off (a robot that is not an LWR4+) is not refused: seek-sim's
// cell, a Cartesian robot, runs it.
TEST(SafetyEnvelope, APlanIsNotWalkedThroughTheArmWhenTheCheckIsOff) {
  const Refused r = refused(straight_plan(ToolVector(0, 0, 0, 3.5), 12.0), one_plan());
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kPlanExhausted);
  EXPECT_EQ(r.refusal.limit, EnvelopeLimit::kNone);
}

// A search's plan a few millimetres across is walked and passes.
TEST(SafetyEnvelope, ASearchPlanWalkedThroughTheArmRuns) {
  const Refused r = refused(straight_plan(ToolVector(0.012, 0, 0, 0.3), 4.0), one_plan(),
                            kinematics::PathLimits{});
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kPlanExhausted);
  EXPECT_EQ(r.refusal.limit, EnvelopeLimit::kNone);
}

// A taught fixture frame turned 30 degrees: the plan's 12 mm along its x are commanded along
// the frame's x in the base frame, not the base's. (The tool itself lags the setpoint more
// across the base's y: FRI's stiffness is diagonal in base axes, and the motion-aligned
// stiffness projected onto them is 1200 N/m in x but 600 in y against the same friction.)
TEST(TaskFrame, APlanAlongTheFramesXIsCommandedAlongItInTheBaseFrame) {
  ControllerSettings controller;
  controller.frame_yaw = 30 * std::numbers::pi / 180;
  ControlLoop loop(away_from_the_hole(), one_plan(), controller);
  auto plan = straight_plan(ToolVector(0.012, 0, 0, 0), 4.0);
  loop.io.offer(plan.get());
  Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = Eigen::Vector2d::Zero();
  Eigen::Vector2d tool_from = Eigen::Vector2d::Zero(), tool_to = Eigen::Vector2d::Zero();
  bool began = false;
  loop.sensor = [&](RobotState& s) {
    if (loop.runner.phase() != Phase::kRunning) return;
    if (!began) {
      from = loop.last_setpoint.head<2>();
      tool_from = s.pose.head<2>();
    }
    began = true;
    to = loop.last_setpoint.head<2>();
    tool_to = s.pose.head<2>();
  };
  ASSERT_TRUE(loop.run_trial(20000));
  EXPECT_EQ(loop.io.outcome()->outcome, fri::TrialOutcome::kPlanExhausted);
  const Eigen::Vector2d commanded = to - from, moved = tool_to - tool_from;
  EXPECT_NEAR(commanded.norm(), 0.012, 0.0005);
  EXPECT_NEAR(std::atan2(commanded.y(), commanded.x()), 30 * std::numbers::pi / 180, 0.01);
  EXPECT_NEAR(std::atan2(moved.y(), moved.x()), 30 * std::numbers::pi / 180, 0.2);
}

// The dry run: after the touch the tool lifts 5 mm and runs the whole plan in the air, without
// a press, and the trial ends as a dry run.
TEST(DryRun, ThePlanRunsInTheAirAboveTheTouchedSurfaceAndEndsAsADryRun) {
  TrialSettings settings = one_plan();
  settings.dry_run.enabled = true;
  ControlLoop loop(away_from_the_hole(), settings);
  auto plan = straight_plan(ToolVector(0.012, 0, 0, 0), 4.0);
  loop.io.offer(plan.get());
  double lowest_moving = 1, from_x = 0, furthest = 0, force = 0;
  bool began = false;
  loop.sensor = [&](RobotState& s) {
    if (loop.runner.phase() != Phase::kRunning) return;
    if (!began) from_x = s.pose[0];
    began = true;
    furthest = std::max(furthest, s.pose[0] - from_x);
    if (s.pose[0] - from_x > 0.001) {  // along the plan, lifted
      lowest_moving = std::min(lowest_moving, s.pose[2]);
      force = std::max(force, s.wrench.head<3>().norm());
    }
  };
  ASSERT_TRUE(loop.run_trial(20000));
  const TrialEvent* e = loop.io.outcome();
  EXPECT_EQ(e->outcome, fri::TrialOutcome::kDryRun);
  // The whole plan ran, and the tool stayed clear: the arm's 3 N of static friction against the
  // hold's 1500 N/m leaves it up to 2 mm short of a setpoint.
  EXPECT_GT(furthest, 0.010);
  EXPECT_GT(lowest_moving - e->contact_height, 0.003);
  EXPECT_LT(force, 0.5);  // nothing touched in the air
}

// Something in the plan's way in the air (6 N on the tool once it moves): the dry run ends at
// the force limit with the ramp.
TEST(DryRun, AnythingMetInTheAirEndsItAtTheForceLimit) {
  TrialSettings settings = one_plan();
  settings.dry_run.enabled = true;
  int samples = 0;
  const Ending r = run(
      [&](RobotState& s, const ControlLoop& loop) {
        if (running(loop) && ++samples > 2000) s.wrench[0] += 6;
      },
      settings);
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kForceLimit);
  EXPECT_TRUE(r.ramped_to_monitor);
}

// A dry run holds plans to its own speed limit too: 12 mm in 0.1 s is 120 mm/s, past 100.
TEST(DryRun, APlanFasterThanTheDryRunsSpeedIsRefusedBeforeItRuns) {
  TrialSettings settings = one_plan();
  settings.dry_run.enabled = true;
  settings.dry_run.max_speed = 0.1;
  const Refused r = refused(straight_plan(ToolVector(0.012, 0, 0, 0), 0.1), settings);
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kSpeedLimit);
  EXPECT_DOUBLE_EQ(r.refusal.bound, 0.1);
}

}  // namespace
}  // namespace seek::control
