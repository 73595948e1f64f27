// The trial state machine alone, against a scripted program: the handshake, without a cell.

#include "robot_agent/control/trial_runner.h"

#include <gtest/gtest.h>

#include <numbers>

#include "services/fri/handshake.h"

namespace seek::control {
namespace {

// Records what the runner asks of its shell; never has a plan.
class ScriptedIo : public TrialIo {
 public:
  void request_plan(const PlanRequest&) override { ++plan_requests; }
  ExecutablePlan* take_plan() override { return nullptr; }
  bool planner_gave_up(int) override { return false; }
  void retire_plan(ExecutablePlan*) override {}
  void event(const TrialEvent& e) override { events.push_back(e); }
  void record(const RecordingSample&) override {}
  int plan_requests = 0;
  std::vector<TrialEvent> events;
};

RobotState offering(int trial, std::int32_t campaign) {
  RobotState s;
  s.fri_state = fri::State::kMonitor;
  s.quality = fri::Quality::kPerfect;
  s.program = fri::ProgramState::kTrialReady;
  s.trial = trial;
  s.trials = 3;
  s.campaign = campaign;
  s.drives_on = true;
  return s;
}

TEST(TrialRunner, AnOfferedTrialBeginsAndAsksForAPlan) {
  ScriptedIo io;
  TrialRunner runner(ControllerSettings{}, CommandLimits{}, TrialSettings{}, io);
  for (int i = 0; i < 5; ++i) runner.cycle(offering(2, 7), 0.001);
  EXPECT_EQ(io.plan_requests, 1);
  ASSERT_FALSE(io.events.empty());
  EXPECT_EQ(io.events[0].kind, TrialEvent::Kind::kBegin);
  EXPECT_EQ(io.events[0].trial, 2);
}

TEST(TrialRunner, ATrialTheJournalClosedAsInterruptedIsEndedNotRunAgain) {
  ScriptedIo io;
  TrialRunner runner(ControllerSettings{}, CommandLimits{}, TrialSettings{}, io);
  runner.set_interrupted_trial(7, 2);
  CycleAnswer out;
  for (int i = 0; i < 5; ++i) out = runner.cycle(offering(2, 7), 0.001);
  EXPECT_EQ(io.plan_requests, 0);
  EXPECT_TRUE(io.events.empty());
  EXPECT_EQ(out.handshake.state, fri::RemoteState::kDone);
  EXPECT_EQ(out.handshake.trial, 2);
  EXPECT_EQ(out.handshake.outcome, fri::TrialOutcome::kInterrupted);
  // The next trial, or the same number in another campaign, runs as usual.
  runner.cycle(offering(3, 7), 0.001);
  EXPECT_EQ(io.plan_requests, 1);
}

TEST(TrialRunner, TheSameTrialNumberInAnotherCampaignIsNotTheInterruptedOne) {
  ScriptedIo io;
  TrialRunner runner(ControllerSettings{}, CommandLimits{}, TrialSettings{}, io);
  runner.set_interrupted_trial(7, 2);
  runner.cycle(offering(2, 8), 0.001);
  EXPECT_EQ(io.plan_requests, 1);
}

}  // namespace
// What FriCycle sends: the answer, field by field, with the wrench turned into the tool frame.
TEST(TrialRunner, AnAnswerIsEncodedOntoTheWireFieldByField) {
  CycleAnswer a;
  a.command.setpoint << 0.1, -0.2, 0.3, 0.4;
  a.command.stiffness << 2000, 2100, 1500, 80;
  a.command.stiffness_tilt = 120;
  a.command.wrench << 4, 0, -10, 0.5;  // base axes
  a.handshake = {fri::RemoteState::kDone, 12, fri::TrialOutcome::kForceLimit};
  fri::Command c;
  encode(a, std::numbers::pi / 2, &c);
  EXPECT_EQ(c.flags, fri::flags::kCartesianImpedance);
  EXPECT_TRUE(tool_pose_of(c.cartesian_pose).isApprox(a.command.setpoint, 1e-6));
  EXPECT_FLOAT_EQ(c.cartesian_stiffness[2], 1500);
  EXPECT_FLOAT_EQ(c.cartesian_stiffness[4], 120);
  EXPECT_NEAR(c.additional_wrench[0], 0, 1e-5);  // +x in base is -y in a tool turned by 90°
  EXPECT_NEAR(c.additional_wrench[1], -4, 1e-5);
  EXPECT_FLOAT_EQ(c.additional_wrench[2], -10);
  EXPECT_FLOAT_EQ(c.additional_wrench[3], 0.5);
  EXPECT_EQ(c.krl.ints[fri::krl::kRemoteState], static_cast<std::int32_t>(fri::RemoteState::kDone));
  EXPECT_EQ(c.krl.ints[fri::krl::kRemoteTrial], 12);
  EXPECT_EQ(c.krl.ints[fri::krl::kOutcome],
            static_cast<std::int32_t>(fri::TrialOutcome::kForceLimit));
}

}  // namespace seek::control
