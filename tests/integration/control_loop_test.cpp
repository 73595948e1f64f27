// The trial state machine against the in-process controller and physics: success and every way a
// trial can end otherwise, with no setpoint jump and nothing non-finite on the wire.

#include "tests/support/control_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "robot_agent/control/trial_runner.h"

namespace seek::control {
namespace {

using testing::ControlLoop;
using testing::straight_plan;

sim::CampaignOptions campaign_from(double x, int trials = 1) {
  sim::CampaignOptions c;
  c.trials = trials;
  c.start_centre = {x, 0};
  c.start_radius = 0;
  return c;
}

void expect_clean(const ControlLoop& loop) {
  // The first command after monitor mode equals what the controller held, so the largest step is
  // the rate limit's, also when the setpoint settles after a trial.
  EXPECT_LE(loop.max_setpoint_step, CommandLimits{}.max_step + 1e-6);
  EXPECT_TRUE(loop.finite);
  EXPECT_EQ(loop.cell.warnings(), 0);
}

TEST(TrialRunner, AStraightPlanOverTheHoleSucceedsMeasuredFromTheTouchedSurface) {
  // Over the hole and past it: the tool lags the setpoint by its friction over the stiffness.
  ControlLoop loop(campaign_from(-0.006), {});
  auto plan = straight_plan(ToolVector(0.012, 0, 0, 0), 4.0);
  loop.io.offer(plan.get());
  ASSERT_TRUE(loop.run_trial(10000));
  const TrialEvent* outcome = loop.io.outcome();
  EXPECT_EQ(outcome->outcome, fri::TrialOutcome::kSuccess);
  EXPECT_GT(outcome->time_to_success, 0.3);
  EXPECT_GT(outcome->path_covered, 0.003);
  EXPECT_EQ(outcome->plans, 1);
  // The touch found the surface: the program starts the tool 0.5 mm above it (z = 0).
  EXPECT_NEAR(outcome->contact_height, 0.0, 2e-5);
  EXPECT_GT(outcome->max_force, 5.0);  // the press, low-passed
  EXPECT_EQ(loop.io.events[0].kind, TrialEvent::Kind::kBegin);
  // The first plan, then its continuation, asked for as that plan arrived and never needed.
  EXPECT_EQ(loop.io.requests, 2);
  EXPECT_EQ(loop.io.last_request.continuation, 1);
  for (int i = 0; i < 100; ++i) loop.cycle();
  const auto truth = loop.program.take_completed();
  ASSERT_EQ(truth.size(), 1u);
  EXPECT_TRUE(truth[0].inserted);
  EXPECT_EQ(truth[0].agent_outcome, fri::TrialOutcome::kSuccess);
  expect_clean(loop);
}

TEST(TrialRunner, AStartOverTheHoleSeatsWhileTouching) {
  ControlLoop loop(campaign_from(0.0), {});
  auto plan = straight_plan(ToolVector(0.005, 0, 0, 0), 2.0);
  loop.io.offer(plan.get());
  ASSERT_TRUE(loop.run_trial(10000));
  EXPECT_EQ(loop.io.outcome()->outcome, fri::TrialOutcome::kSuccess);
  for (int i = 0; i < 100; ++i) loop.cycle();
  const auto truth = loop.program.take_completed();
  ASSERT_EQ(truth.size(), 1u);
  EXPECT_TRUE(truth[0].inserted);
  EXPECT_TRUE(truth[0].started_within_catch);
  expect_clean(loop);
}

TEST(TrialRunner, AForceOnTheBoresBottomPastTheEngagementDepthIsASuccess) {
  // The press on the bottom of the bore exceeds this force limit before the success hold ends:
  // the part is in the hole, and journal and truth must both say so.
  TrialSettings settings;
  settings.force_limit = 3;
  settings.success_hold = 0.5;
  ControlLoop loop(campaign_from(0.0), settings);
  auto plan = straight_plan(ToolVector(0.005, 0, 0, 0), 2.0);
  loop.io.offer(plan.get());
  ASSERT_TRUE(loop.run_trial(10000));
  const TrialEvent* outcome = loop.io.outcome();
  EXPECT_EQ(outcome->outcome, fri::TrialOutcome::kSuccess);
  EXPECT_GT(outcome->max_force, settings.force_limit);
  for (int i = 0; i < 100; ++i) loop.cycle();
  const auto truth = loop.program.take_completed();
  ASSERT_EQ(truth.size(), 1u);
  EXPECT_TRUE(truth[0].inserted);
  EXPECT_EQ(loop.krc.state(), fri::State::kMonitor);
  expect_clean(loop);
}

TEST(TrialRunner, NoSurfaceWithinTheTouchTravelEndsTheTrial) {
  sim::CampaignOptions campaign = campaign_from(-0.012);
  campaign.start_height = 0.05;  // 50 mm up: the touch gives up after 30 mm
  ControlLoop loop(campaign, {});
  auto plan = straight_plan(ToolVector(0.005, 0, 0, 0), 2.0);
  loop.io.offer(plan.get());
  ASSERT_TRUE(loop.run_trial(20000));
  EXPECT_EQ(loop.io.outcome()->outcome, fri::TrialOutcome::kNoContact);
  expect_clean(loop);
}

TEST(TrialRunner, APlanThatRunsOutWithoutContinuationsIsExhausted) {
  TrialSettings settings;
  settings.max_continuations = 0;
  ControlLoop loop(campaign_from(-0.012), settings);
  auto plan = straight_plan(ToolVector(-0.005, 0, 0, 0), 1.0);  // away from the hole
  loop.io.offer(plan.get());
  ASSERT_TRUE(loop.run_trial(10000));
  EXPECT_EQ(loop.io.outcome()->outcome, fri::TrialOutcome::kPlanExhausted);
  expect_clean(loop);
}

TEST(TrialRunner, AContinuationStartsWhereThePlanEnded) {
  TrialSettings settings;
  settings.max_continuations = 1;
  ControlLoop loop(campaign_from(-0.012), settings);
  auto first = straight_plan(ToolVector(0.004, 0, 0, 0), 1.0);  // not far enough
  loop.io.offer(first.get());
  // The continuation is asked for as soon as the first plan arrives, before the robot moves,
  // from where that plan will end, in the search frame.
  for (int i = 0; i < 6000 && loop.io.requests < 2; ++i) loop.cycle();
  ASSERT_EQ(loop.io.requests, 2);
  EXPECT_EQ(loop.runner.phase(), Phase::kReady);
  EXPECT_EQ(loop.io.last_request.continuation, 1);
  EXPECT_DOUBLE_EQ(loop.io.last_request.start[0], 0.004);
  auto second = straight_plan(ToolVector(0.02, 0, 0, 0), 2.0, loop.io.last_request.start);
  loop.io.offer(second.get());
  ASSERT_TRUE(loop.run_trial(10000));
  EXPECT_EQ(loop.io.outcome()->outcome, fri::TrialOutcome::kSuccess);
  EXPECT_EQ(loop.io.outcome()->plans, 2);
  EXPECT_EQ(loop.io.requests, 2);  // the second plan asks for nothing: it is the last allowed
  expect_clean(loop);
}

TEST(TrialRunner, APlanLeftFromAnEndedTrialIsDroppedNotRun) {
  // A continuation prefetched for a trial that seated before needing it arrives late: it is
  // retired, and the plan this trial asked for runs.
  ControlLoop loop(campaign_from(-0.006), {});
  auto stale = straight_plan(ToolVector(-0.03, 0, 0, 0), 1.0);  // away from the hole
  stale->trial = 99;
  stale->continuation = 1;
  std::strcpy(stale->plan_id.data(), "stale");
  auto plan = straight_plan(ToolVector(0.012, 0, 0, 0), 4.0);
  std::strcpy(plan->plan_id.data(), "wanted");
  loop.io.offer(stale.get());
  loop.io.offer(plan.get());
  ASSERT_TRUE(loop.run_trial(10000));
  EXPECT_EQ(loop.io.outcome()->outcome, fri::TrialOutcome::kSuccess);
  EXPECT_EQ(loop.io.outcome()->plans, 1);
  EXPECT_STREQ(loop.io.outcome()->plan_ids[0].data(), "wanted");
  EXPECT_GE(loop.io.retired, 1);
  expect_clean(loop);
}

// A pass at 10 mm/s whose chord misses the hole's axis by 0.6 mm: beyond the 0.37 mm catch
// radius a plan alone has at that speed (services/sim/README.md, catch map), within the 0.85 mm
// geometric catch zone. Without the reflex the plan drags the tool over the chamfer and out
// (slid past); with it the tool is let in where it dipped.
struct ChordPass {
  TrialEvent outcome;
  sim::TrialTruth truth;
};
ChordPass chord_pass(const TrialSettings& settings, double offset = 0.0006) {
  sim::CampaignOptions campaign = campaign_from(-0.006);
  campaign.start_centre.y() = offset;
  ControlLoop loop(campaign, settings);
  auto plan = straight_plan(ToolVector(0.012, 0, 0, 0), 1.2);
  loop.io.offer(plan.get());
  EXPECT_TRUE(loop.run_trial(20000));
  for (int i = 0; i < 100; ++i) loop.cycle();
  auto truth = loop.program.take_completed();
  EXPECT_EQ(truth.size(), 1u);
  expect_clean(loop);
  return {*loop.io.outcome(), truth.empty() ? sim::TrialTruth{} : truth[0]};
}

TEST(TrialRunner, WithoutTheReflexAPassBeyondTheCatchRadiusSlidesPast) {
  TrialSettings settings;
  settings.max_continuations = 0;
  settings.reflex.enabled = false;
  const ChordPass pass = chord_pass(settings);
  EXPECT_EQ(pass.outcome.outcome, fri::TrialOutcome::kPlanExhausted);
  EXPECT_EQ(pass.outcome.triggers, 0);
  EXPECT_FALSE(pass.truth.inserted);
  EXPECT_EQ(pass.truth.reason, "slid past");
  ASSERT_FALSE(pass.truth.dips.empty());  // it dipped into the chamfer, and came out again
  EXPECT_FALSE(pass.truth.dips[0].inserted);
}

TEST(TrialRunner, TheReflexSeatsAPassBeyondTheCatchRadius) {
  TrialSettings settings;
  settings.max_continuations = 0;
  // 0.85 mm: the edge of the geometric catch zone.
  for (double offset : {0.0004, 0.0006, 0.00085}) {
    SCOPED_TRACE(offset);
    const ChordPass pass = chord_pass(settings, offset);
    EXPECT_EQ(pass.outcome.outcome, fri::TrialOutcome::kSuccess);
    ASSERT_EQ(pass.outcome.triggers, 1);
    const ReflexTrigger& trigger = pass.outcome.trigger[0];
    EXPECT_TRUE(trigger.seated);
    EXPECT_GE(trigger.depth, settings.reflex.trigger_depth);
    EXPECT_LT(trigger.depth, 0.00085);  // on the chamfer, not yet in the bore
    // Frozen where the tool dipped: within the chamfer's rim of the hole's axis, which is at
    // (6 mm, -offset) in the search frame.
    EXPECT_LT(std::hypot(trigger.position[0] - 0.006, trigger.position[1] + offset), 0.00085);
    EXPECT_TRUE(pass.truth.inserted);
    ASSERT_FALSE(pass.truth.dips.empty());
    EXPECT_TRUE(pass.truth.dips.back().inserted);
    EXPECT_GE(trigger.time, pass.truth.dips.back().start - 0.02);
    EXPECT_LE(trigger.time, pass.truth.dips.back().end);
  }
}

TEST(TrialRunner, ATriggerThatDoesNotSeatResumesThePlanWhereItPaused) {
  // Held stiffly where it dipped and barely pressed, the tool cannot slide down the chamfer's
  // slope: it stays on the rim for the seat time, and the plan goes on.
  TrialSettings settings;
  settings.max_continuations = 0;
  settings.reflex.press_force = 0.1;
  settings.reflex.lateral_stiffness = 1500;
  settings.reflex.seat_time = 0.3;
  const ChordPass pass = chord_pass(settings);
  EXPECT_EQ(pass.outcome.outcome, fri::TrialOutcome::kPlanExhausted);
  ASSERT_GE(pass.outcome.triggers, 1);
  EXPECT_FALSE(pass.outcome.trigger[0].seated);
  // The whole plan ran: it paused, it did not skip.
  EXPECT_GT(pass.outcome.plan_time, 1.2);
  EXPECT_GT(pass.outcome.duration, 1.2 + settings.reflex.seat_time);
  EXPECT_FALSE(pass.truth.inserted);
  ASSERT_FALSE(pass.truth.dips.empty());
  EXPECT_FALSE(pass.truth.dips[0].inserted);
}

TEST(TrialRunner, EveryAbortPathEndsTheTrialSafely) {
  struct Case {
    const char* name;
    TrialSettings settings;
    ControllerSettings controller;
    fri::TrialOutcome expected;
  };
  std::vector<Case> cases;
  {
    Case c{"force", {}, {}, fri::TrialOutcome::kForceLimit};
    c.settings.force_limit = 5;  // the 10 N pressing force is already too much
    cases.push_back(c);
  }
  {
    Case c{"deviation", {}, {}, fri::TrialOutcome::kDeviation};
    c.settings.deviation_limit = 0.002;
    c.controller.stiffness_along = c.controller.stiffness_perpendicular = 50;  // friction wins
    c.controller.motion_aligned_stiffness = false;
    cases.push_back(c);
  }
  {
    Case c{"timeout", {}, {}, fri::TrialOutcome::kTimeout};
    c.settings.trial_timeout = 0.2;
    cases.push_back(c);
  }
  for (const Case& c : cases) {
    ControlLoop loop(campaign_from(-0.02), c.settings, c.controller);
    auto plan = straight_plan(ToolVector(-0.03, 0, 0, 0), 1.0);
    loop.io.offer(plan.get());
    ASSERT_TRUE(loop.run_trial(20000)) << c.name;
    EXPECT_EQ(loop.io.outcome()->outcome, c.expected) << c.name;
    EXPECT_EQ(loop.krc.state(), fri::State::kMonitor) << c.name;
    expect_clean(loop);
  }
}

TEST(TrialRunner, ALinkFaultEndsTheTrial) {
  ControlLoop loop(campaign_from(-0.02), {});
  auto plan = straight_plan(ToolVector(-0.01, 0, 0, 0), 5.0);
  loop.io.offer(plan.get());
  for (int i = 0; i < 3000 && loop.runner.phase() != Phase::kRunning; ++i) loop.cycle();
  ASSERT_EQ(loop.runner.phase(), Phase::kRunning);
  for (int i = 0; i < 40; ++i) loop.cycle(false);  // the remote's answers are lost
  for (int i = 0; i < 2000 && loop.outcomes() == 0; ++i) loop.cycle();
  ASSERT_EQ(loop.outcomes(), 1);
  const fri::TrialOutcome outcome = loop.io.outcome()->outcome;
  EXPECT_TRUE(outcome == fri::TrialOutcome::kLinkQuality ||
              outcome == fri::TrialOutcome::kControllerFault);
  expect_clean(loop);
}

TEST(TrialRunner, NoPlanNoCommandMode) {
  ControlLoop loop(campaign_from(-0.02), {});
  loop.io.gave_up = true;
  ASSERT_TRUE(loop.run_trial(3000));
  EXPECT_EQ(loop.io.outcome()->outcome, fri::TrialOutcome::kPlannerUnavailable);
  for (int i = 0; i < 200; ++i) loop.cycle();
  const auto truth = loop.program.take_completed();
  ASSERT_EQ(truth.size(), 1u);
  EXPECT_EQ(truth[0].reason, "not started");
}

TEST(TrialRunner, AStopEndsTheTrialAndTheCampaign) {
  ControlLoop loop(campaign_from(-0.02, 5), {});
  auto plan = straight_plan(ToolVector(-0.01, 0, 0, 0), 5.0);
  loop.io.offer(plan.get());
  for (int i = 0; i < 3000 && loop.runner.phase() != Phase::kRunning; ++i) loop.cycle();
  loop.runner.request_stop();
  ASSERT_TRUE(loop.run_trial(3000));
  EXPECT_EQ(loop.io.outcome()->outcome, fri::TrialOutcome::kStopped);
  for (int i = 0; i < 200; ++i) loop.cycle();
  EXPECT_TRUE(loop.runner.stopped());
  EXPECT_TRUE(loop.program.finished());
}

TEST(TrialRunner, RecordingModeFollowsTheTeachersHand) {
  TrialSettings settings;
  settings.recording = true;
  ControlLoop loop(campaign_from(-0.02), settings);
  for (int i = 0; i < 3000 && loop.runner.phase() != Phase::kRecording; ++i) loop.cycle();
  ASSERT_EQ(loop.runner.phase(), Phase::kRecording);
  for (int i = 0; i < 500; ++i) loop.cycle();
  EXPECT_EQ(loop.krc.fault(), fri::ControllerFault::kNone) << fri::to_string(loop.krc.fault());
  EXPECT_GE(loop.io.samples, 49);
  // Nothing holds the tool: the commanded stiffness is the controller's minimum.
  fri::Measurement m;
  loop.krc.measure(&m, ++loop.sequence, loop.time);
  EXPECT_EQ(loop.krc.state(), fri::State::kCommand);
}

}  // namespace
}  // namespace seek::control
