// The cell's safety envelope against the in-process controller and physics, one sensor fault
// at a time: each states what the agent must do and asserts it. The plan slides the tool over
// the flat fixture, 30 mm from the hole, so that nothing but the fault ends it early.

#include <gtest/gtest.h>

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

// The plan would take the tool 12 mm along x; the box allows 5.
TEST(SafetyEnvelope, LeavingTheWorkspaceBoxEndsTheTrial) {
  TrialSettings settings = one_plan();
  settings.envelope.box_max.x() = -0.03 + 0.005;
  const Ending r = run([](RobotState&, const ControlLoop&) {}, settings);
  EXPECT_EQ(r.outcome, fri::TrialOutcome::kOutsideWorkspace);
  EXPECT_TRUE(r.ramped_to_monitor);
}

}  // namespace
}  // namespace seek::control
