// The trial state machine alone, against a scripted program: the handshake, without a cell.

#include "robot_agent/control/trial_runner.h"

#include <gtest/gtest.h>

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

fri::RemoteState remote_state(const fri::Command& c) {
  return static_cast<fri::RemoteState>(c.krl.ints[fri::krl::kRemoteState]);
}

TEST(TrialRunner, AnOfferedTrialBeginsAndAsksForAPlan) {
  ScriptedIo io;
  TrialRunner runner(ControllerSettings{}, CommandLimits{}, TrialSettings{}, io);
  fri::Command out;
  for (int i = 0; i < 5; ++i) runner.cycle(offering(2, 7), 0.001, &out);
  EXPECT_EQ(io.plan_requests, 1);
  ASSERT_FALSE(io.events.empty());
  EXPECT_EQ(io.events[0].kind, TrialEvent::Kind::kBegin);
  EXPECT_EQ(io.events[0].trial, 2);
}

TEST(TrialRunner, ATrialTheJournalClosedAsInterruptedIsEndedNotRunAgain) {
  ScriptedIo io;
  TrialRunner runner(ControllerSettings{}, CommandLimits{}, TrialSettings{}, io);
  runner.set_interrupted_trial(7, 2);
  fri::Command out;
  for (int i = 0; i < 5; ++i) runner.cycle(offering(2, 7), 0.001, &out);
  EXPECT_EQ(io.plan_requests, 0);
  EXPECT_TRUE(io.events.empty());
  EXPECT_EQ(remote_state(out), fri::RemoteState::kDone);
  EXPECT_EQ(out.krl.ints[fri::krl::kRemoteTrial], 2);
  EXPECT_EQ(static_cast<fri::TrialOutcome>(out.krl.ints[fri::krl::kOutcome]),
            fri::TrialOutcome::kInterrupted);
  // The next trial, or the same number in another campaign, runs as usual.
  runner.cycle(offering(3, 7), 0.001, &out);
  EXPECT_EQ(io.plan_requests, 1);
}

TEST(TrialRunner, TheSameTrialNumberInAnotherCampaignIsNotTheInterruptedOne) {
  ScriptedIo io;
  TrialRunner runner(ControllerSettings{}, CommandLimits{}, TrialSettings{}, io);
  runner.set_interrupted_trial(7, 2);
  fri::Command out;
  runner.cycle(offering(2, 8), 0.001, &out);
  EXPECT_EQ(io.plan_requests, 1);
}

}  // namespace
}  // namespace seek::control
