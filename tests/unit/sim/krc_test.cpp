// The controller role, in-process: the handshake, command mode and every way out of it.

#include "services/sim/krc.h"

#include <gtest/gtest.h>

#include "services/sim/campaign.h"

namespace seek::sim {
namespace {

class KrcTest : public ::testing::Test {
 protected:
  KrcTest() : cell_(build_scene({})), krc_(cell_, 0.001) {}
  void TearDown() override { EXPECT_EQ(cell_.warnings(), 0); }

  // One period: measure, then the remote's answer (mirroring unless told), then physics.
  void cycle(const std::function<void(const fri::Measurement&, fri::Command&)>& remote,
             bool answer = true) {
    fri::Measurement m;
    krc_.measure(&m, ++sequence_, time_);
    last_ = m;
    fri::Command c;
    c.header.reflected_sequence = m.header.send_sequence;
    c.flags = fri::flags::kCartesianImpedance;
    c.cartesian_pose = m.commanded_cartesian_pose;
    c.cartesian_stiffness = {1000, 1000, 10, 50, 50, 50};
    c.cartesian_damping = {0.7f, 0.7f, 0.7f, 0.7f, 0.7f, 0.7f};
    if (remote) remote(m, c);
    time_ += 0.001;
    krc_.advance(answer ? &c : nullptr, time_ - 0.00097);
  }
  void run(int cycles,
           const std::function<void(const fri::Measurement&, fri::Command&)>& remote = {}) {
    for (int i = 0; i < cycles; ++i) cycle(remote);
  }

  SimulationCell cell_;
  KrcController krc_;
  std::uint16_t sequence_ = 0;
  double time_ = 0;
  fri::Measurement last_;
};

TEST_F(KrcTest, MonitorModeUntilTheLinkIsGoodAndTheProgramStarts) {
  EXPECT_FALSE(krc_.fri_start());  // no link yet
  run(300);
  EXPECT_EQ(krc_.quality(), fri::Quality::kPerfect);
  EXPECT_GT(krc_.good_link_time(), 0.2);
  EXPECT_EQ(last_.interface.state, fri::State::kMonitor);
  EXPECT_TRUE(krc_.fri_start());
  run(1);
  EXPECT_EQ(last_.interface.state, fri::State::kCommand);
  EXPECT_EQ(last_.robot.control, fri::ControlStrategy::kCartesianImpedance);
}

TEST_F(KrcTest, ThePositionHoldRestsWhereItIsToldAgainstTheArmsFriction) {
  // A move of 7.3 mm in monitor mode: the integral action brings the tool to within the hold's
  // tolerance (2 um, a tenth of the radial clearance of the tightest part, 10 um), where a
  // spring alone stalls up to the static friction over its stiffness short of it. It stays.
  krc_.hold_at(ToolVector(0.02, 0.01, 0.003, 0));
  const ToolVector target(0.0273, 0.0062, 0.0005, 0.05);
  for (int i = 0; i <= 400; ++i) {
    const double s = std::min(1.0, i / 400.0);
    const double blend = s * s * s * (10 - 15 * s + 6 * s * s);  // minimum jerk
    krc_.move_hold(ToolVector(0.02, 0.01, 0.003, 0) +
                   blend * (target - ToolVector(0.02, 0.01, 0.003, 0)));
    run(1);
  }
  run(1000);
  EXPECT_TRUE(krc_.settled());
  EXPECT_LT((cell_.pose() - target).head<3>().cwiseAbs().maxCoeff(), kHold.tolerance);
  EXPECT_LT(std::abs(cell_.pose()[3] - target[3]), kHold.tolerance_rz);
  // It stays there: MuJoCo's soft friction creeps it to the dead band's edge, where the
  // integral takes it back; no hunting out of twice the band.
  for (int i = 0; i < 2000; ++i) {
    run(1);
    ASSERT_LT((cell_.pose() - target).head<3>().cwiseAbs().maxCoeff(), 2 * kHold.tolerance) << i;
  }
}

TEST_F(KrcTest, ARestingToolIsExactlyStillHoweverLongTheRemoteTakes) {
  krc_.hold_at(ToolVector(0.02, 0.01, 0.003, 0));
  run(500);
  ASSERT_TRUE(krc_.settled());
  krc_.set_resting(true);
  const ToolVector before = cell_.pose();
  const double t = cell_.time();
  run(3000);
  EXPECT_EQ(cell_.pose(), before);
  EXPECT_NEAR(cell_.time() - t, 3.0, 1e-9);  // the clock runs on
  ASSERT_TRUE(krc_.fri_start());             // and command mode moves it again
  run(1, [](const fri::Measurement&, fri::Command& c) { c.additional_wrench[0] = 20; });
  run(50);
  EXPECT_NE(cell_.pose(), before);
}

TEST_F(KrcTest, CommandsMoveThePegOverTheHoleAndItInserts) {
  krc_.hold_at(ToolVector(0.0025, 0.0, 0.0005, 0));
  run(300);
  ASSERT_TRUE(krc_.fri_start());
  // Walk the setpoint past the hole at 10 mm/s, stiff along x (the tool lags the setpoint by
  // the friction over the stiffness), pressing down with 10 N.
  run(2000, [&](const fri::Measurement&, fri::Command& c) {
    const ToolVector setpoint = tool_pose_of(c.cartesian_pose);
    c.cartesian_pose =
        frame_of(ToolVector(std::max(-0.0015, setpoint[0] - 0.00001), 0, setpoint[2], 0));
    c.cartesian_stiffness[0] = 5000;
    c.additional_wrench = {0, 0, -10, 0, 0, 0};
  });
  EXPECT_EQ(krc_.state(), fri::State::kCommand);
  EXPECT_LT(cell_.pose()[2], -cell_.scene().engagement_depth);
  EXPECT_GT(last_.estimated_external_wrench[2], 1.0);  // the hole's bottom pushes back
}

TEST_F(KrcTest, MissedAnswersAreBridgedForTwentyMillisecondsThenTheControllerStopsAndHolds) {
  run(300);
  ASSERT_TRUE(krc_.fri_start());
  run(50);
  for (int i = 0; i < 20; ++i) cycle({}, false);
  EXPECT_EQ(krc_.state(), fri::State::kCommand) << "20 ms of missing answers are bridged";
  EXPECT_EQ(krc_.bridged(), 20u);
  EXPECT_EQ(krc_.quality(), fri::Quality::kBad);  // 80 of the last 100 answered
  const ToolVector held = cell_.pose();
  cycle({}, false);
  EXPECT_EQ(krc_.state(), fri::State::kMonitor);
  EXPECT_EQ(krc_.fault(), fri::ControllerFault::kAnswersLost);
  run(1);
  EXPECT_EQ(last_.robot.error, static_cast<std::uint16_t>(fri::ControllerFault::kAnswersLost));
  EXPECT_FALSE(krc_.fri_start());  // not until the link is good again
  run(200);
  EXPECT_LT((cell_.pose() - held).head<3>().norm(), 2e-4) << "it holds where it stopped";
}

TEST_F(KrcTest, ScatteredMissesGradeTheLinkDownAndBelowBadEndCommandMode) {
  run(300);
  ASSERT_TRUE(krc_.fri_start());
  // Every third answer missing: each is bridged, but two in three answered is unacceptable.
  for (int i = 0; i < 150 && krc_.state() == fri::State::kCommand; ++i) cycle({}, i % 3 != 0);
  EXPECT_EQ(krc_.state(), fri::State::kMonitor);
  EXPECT_EQ(krc_.fault(), fri::ControllerFault::kLinkQuality);
  EXPECT_EQ(krc_.quality(), fri::Quality::kUnacceptable);
}

TEST_F(KrcTest, ASingleMissedAnswerIsBridgedByExtrapolatingTheLastMotion) {
  run(300);
  ASSERT_TRUE(krc_.fri_start());
  const double step = 0.00002;  // 20 mm/s along x
  auto advancing = [&](const fri::Measurement& m, fri::Command& c) {
    ToolVector setpoint = tool_pose_of(m.commanded_cartesian_pose);
    setpoint[0] += step;
    c.cartesian_pose = frame_of(setpoint);
  };
  run(20, advancing);
  cycle(advancing);
  const double before = last_.commanded_cartesian_pose[3];
  cycle({}, false);  // missed: the controller carries the setpoint on by one step
  cycle({}, false);  // missed again: it holds
  run(1);
  EXPECT_NEAR(last_.commanded_cartesian_pose[3], before + 2 * step, 1e-6);
  EXPECT_EQ(krc_.state(), fri::State::kCommand);
  EXPECT_EQ(krc_.bridged(), 2u);
}

TEST_F(KrcTest, TheLinkIsGradedFromAnswerRateAndLatency) {
  fri::LinkSummary link;
  link.window = 99;
  link.answer_rate = 1.0f;
  link.latency = 0.0001f;
  link.jitter = 0.0001f;
  EXPECT_EQ(fri::grade(link, 0.001), fri::Quality::kPerfect);
  link.latency = 0.0003f;  // over a fifth of the period
  EXPECT_EQ(fri::grade(link, 0.001), fri::Quality::kOk);
  link.latency = 0.0006f;  // over half of it
  EXPECT_EQ(fri::grade(link, 0.001), fri::Quality::kBad);
  link.latency = 0.0001f;
  link.answer_rate = 0.9f;
  EXPECT_EQ(fri::grade(link, 0.001), fri::Quality::kBad);
  link.answer_rate = 0.7f;
  EXPECT_EQ(fri::grade(link, 0.001), fri::Quality::kUnacceptable);
  fri::LinkGrading lenient;
  lenient.bad_answer_rate = 0.5f;
  EXPECT_EQ(fri::grade(link, 0.001, lenient), fri::Quality::kBad);
}

TEST_F(KrcTest, EveryBadCommandEndsCommandMode) {
  const std::vector<
      std::pair<fri::ControllerFault, std::function<void(const fri::Measurement&, fri::Command&)>>>
      cases = {
          {fri::ControllerFault::kFlagsChanged,
           [](const fri::Measurement&, fri::Command& c) { c.flags = fri::flags::kJointPosition; }},
          {fri::ControllerFault::kUninitialisedSetpoint,
           [](const fri::Measurement&, fri::Command& c) { c.cartesian_pose = {}; }},
          {fri::ControllerFault::kSetpointJump,
           [](const fri::Measurement&, fri::Command& c) { c.cartesian_pose[3] += 0.01f; }},
          {fri::ControllerFault::kLimitsExceeded,
           [](const fri::Measurement&, fri::Command& c) { c.cartesian_stiffness[0] = 6000; }},
          {fri::ControllerFault::kLimitsExceeded,
           [](const fri::Measurement&, fri::Command& c) { c.cartesian_damping[1] = 0.05f; }},
          {fri::ControllerFault::kLimitsExceeded,
           [](const fri::Measurement&, fri::Command& c) { c.additional_wrench[2] = -200; }},
      };
  for (const auto& [fault, bad] : cases) {
    krc_.hold_at(ToolVector(0.02, 0, 0.0005, 0));
    run(300);
    ASSERT_TRUE(krc_.fri_start());
    run(10);
    const ToolVector before = cell_.pose();
    cycle(bad);
    EXPECT_EQ(krc_.state(), fri::State::kMonitor) << to_string(fault);
    EXPECT_EQ(krc_.fault(), fault) << to_string(fault);
    run(200);  // and it holds where it was
    EXPECT_LT((cell_.pose() - before).head<2>().norm(), 1e-4) << to_string(fault);
  }
}

TEST_F(KrcTest, TheRobotProgramSequencesTrialsThroughTheKrlHandshake) {
  CampaignOptions options;
  options.trials = 2;
  options.start_centre = {0.0004, 0};  // inside the catch radius: the chamfers centre it
  options.start_radius = 0;
  RobotProgram program(cell_.scene(), options);
  auto remote = [&](fri::RemoteState state, int trial,
                    fri::TrialOutcome outcome = fri::TrialOutcome::kNone) {
    return [=](const fri::Measurement&, fri::Command& c) {
      c.krl.ints[fri::krl::kRemoteState] = static_cast<std::int32_t>(state);
      c.krl.ints[fri::krl::kRemoteTrial] = trial;
      c.krl.ints[fri::krl::kOutcome] = static_cast<std::int32_t>(outcome);
      if (state == fri::RemoteState::kRunning) c.additional_wrench = {0, 0, -10, 0, 0, 0};
    };
  };
  auto step = [&](const std::function<void(const fri::Measurement&, fri::Command&)>& r) {
    cycle(r);
    program.tick(krc_);
  };
  // The program moves the arm from its park pose to the start first, and lets it settle.
  for (int i = 0; i < 3000 && last_.krl.ints[fri::krl::kProgramState] !=
                                  static_cast<int>(fri::ProgramState::kTrialReady);
       ++i)
    step(remote(fri::RemoteState::kIdle, 0));
  EXPECT_EQ(last_.krl.ints[fri::krl::kProgramState],
            static_cast<int>(fri::ProgramState::kTrialReady));
  EXPECT_EQ(last_.krl.ints[fri::krl::kTrial], 1);
  for (int i = 0; i < 300 && krc_.state() != fri::State::kCommand; ++i)
    step(remote(fri::RemoteState::kReady, 1));
  ASSERT_EQ(krc_.state(), fri::State::kCommand);
  for (int i = 0; i < 1000; ++i) step(remote(fri::RemoteState::kRunning, 1));
  step(remote(fri::RemoteState::kDone, 1, fri::TrialOutcome::kSuccess));
  EXPECT_EQ(krc_.state(), fri::State::kMonitor);
  const std::vector<TrialTruth> done = program.take_completed();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].inserted);
  EXPECT_TRUE(done[0].started_within_catch);
  EXPECT_EQ(done[0].reason, "inserted");
  EXPECT_EQ(done[0].agent_outcome, fri::TrialOutcome::kSuccess);
  EXPECT_GT(done[0].time_to_insertion, 0);
  for (int i = 0; i < 200; ++i)
    step(remote(fri::RemoteState::kDone, 1, fri::TrialOutcome::kSuccess));
  EXPECT_EQ(last_.krl.ints[fri::krl::kTrial], 2);
  step(remote(fri::RemoteState::kStop, 1));
  EXPECT_TRUE(program.finished());
}

}  // namespace
}  // namespace seek::sim
