// seek-sim as a process, driven over real UDP by a test remote through the robot-program
// handshake: a peg pressed over the hole inserts, one pressed 10 mm off does not, and a remote
// that stops answering makes the controller drop to monitor mode and hold.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <thread>

#include "services/sim/krc.h"
#include "tests/support/background_process.h"
#include "tests/support/fri_test_remote.h"
#include "tests/support/process.h"

namespace seek {
namespace {

using testing::FriTestRemote;
using ::testing::HasSubstr;

class SimProcess : public testing::BackgroundProcess {
 public:
  explicit SimProcess(const std::vector<std::string>& args)
      : BackgroundProcess(with_binary(args), "") {}

 private:
  static std::vector<std::string> with_binary(std::vector<std::string> args) {
    args.insert(args.begin(), testing::binary("seek-sim"));
    return args;
  }
};

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

sim::ToolVector measured(const fri::Measurement& m) {
  return sim::tool_pose_of(m.measured_cartesian_pose);
}

// Runs the handshake for `trial` up to command mode.
void enter_command_mode(FriTestRemote& remote, int trial) {
  ASSERT_TRUE(remote.until(
      [&](const fri::Measurement& m) {
        return FriTestRemote::program_state(m) == fri::ProgramState::kTrialReady &&
               FriTestRemote::trial(m) == trial;
      },
      20000));
  remote.set_remote_state(fri::RemoteState::kReady, trial);
  ASSERT_TRUE(remote.until(
      [](const fri::Measurement& m) { return m.interface.state == fri::State::kCommand; }, 5000));
  remote.set_remote_state(fri::RemoteState::kRunning, trial);
}

TEST(SimProcess, APegOverTheHoleSeatsAndOneTenMillimetresOffDoesNot) {
  const std::string dir = testing::scratch_directory("SimProcess.Inserts");
  FriTestRemote remote;
  SimProcess sim({"--remote", "127.0.0.1:" + std::to_string(remote.port()), "--trials", "2",
                  "--start-centre", "0.0004,0", "--start-radius", "0", "-o", dir, "-q"});

  // Trial 1: press down where it stands, over the hole (inside the catch radius).
  enter_command_mode(remote, 1);
  const double depth = 0.010;  // the engagement depth
  const bool inserted =
      remote.until([&](const fri::Measurement& m) { return measured(m)[2] < -depth; }, 3000,
                   [](const fri::Measurement&, fri::Command& c) { c.additional_wrench[2] = -10; });
  EXPECT_TRUE(inserted);
  int held = 0;  // stay in a moment: inserted means past the depth for 50 ms
  remote.until([&](const fri::Measurement&) { return ++held > 100; }, 200,
               [](const fri::Measurement&, fri::Command& c) { c.additional_wrench[2] = -10; });
  remote.set_remote_state(fri::RemoteState::kDone, 1, fri::TrialOutcome::kSuccess);
  ASSERT_TRUE(remote.until(
      [](const fri::Measurement& m) { return m.interface.state == fri::State::kMonitor; }, 1000));

  // Trial 2: first 10 mm away (held up), then press.
  enter_command_mode(remote, 2);
  const sim::ToolVector start = measured(remote.last());
  int cycles = 0;
  remote.until([&](const fri::Measurement&) { return ++cycles > 2500; }, 3000,
               [&](const fri::Measurement&, fri::Command& c) {
                 sim::ToolVector set = sim::tool_pose_of(c.cartesian_pose);
                 set[0] = std::min(start[0] + 0.010, set[0] + 0.00001);  // 10 mm/s
                 c.cartesian_pose = sim::frame_of(set);
                 c.cartesian_stiffness[2] = 2000;  // z held at the start height while moving
                 if (cycles > 1200) {
                   c.cartesian_stiffness[2] = 10;
                   c.additional_wrench[2] = -10;
                 }
               });
  EXPECT_GT(measured(remote.last())[2], -0.001);  // on the surface, not in the hole
  remote.set_remote_state(fri::RemoteState::kDone, 2, fri::TrialOutcome::kPlanExhausted);
  remote.until(
      [](const fri::Measurement& m) {
        return FriTestRemote::program_state(m) == fri::ProgramState::kStopped;
      },
      2000);
  // The campaign is over; seek-sim exits by itself.
  while (remote.cycle({}, true, std::chrono::milliseconds(500))) {
  }
  EXPECT_EQ(sim.wait(), 0);

  const std::vector<std::string> truth = read_lines(dir + "/truth.jsonl");
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_THAT(truth[0], HasSubstr("\"inserted\":true"));
  EXPECT_THAT(truth[0], HasSubstr("\"started_within_catch\":true"));
  EXPECT_THAT(truth[0], HasSubstr("\"agent_outcome\":\"success\""));
  EXPECT_THAT(truth[1], HasSubstr("\"inserted\":false"));
  EXPECT_THAT(truth[1], HasSubstr("\"agent_outcome\":\"plan exhausted\""));
}

TEST(SimProcess, AnUnansweringRemoteDropsTheControllerToMonitorModeWhereItHolds) {
  const std::string dir = testing::scratch_directory("SimProcess.Drop");
  FriTestRemote remote;
  SimProcess sim({"--remote", "127.0.0.1:" + std::to_string(remote.port()), "--trials", "1",
                  "--start-centre", "0.02,0", "--start-radius", "0", "--answer-timeout", "0.002",
                  "-o", dir, "-q"});
  enter_command_mode(remote, 1);
  remote.until([](const fri::Measurement&) { return false; }, 200);  // a while in command mode
  // Silence: measurements keep coming, unanswered.
  for (int i = 0; i < 60; ++i) ASSERT_TRUE(remote.cycle({}, false));
  // Answering again: the controller is in monitor mode with an error and holds still.
  remote.cycle();
  EXPECT_EQ(remote.last().interface.state, fri::State::kMonitor);
  EXPECT_NE(remote.last().robot.error, 0);
  EXPECT_LT(remote.last().interface.quality, fri::Quality::kOk);
  const sim::ToolVector held = measured(remote.last());
  remote.until([](const fri::Measurement&) { return false; }, 300);
  EXPECT_LT((measured(remote.last()) - held).head<3>().norm(), 1e-4);
  remote.set_remote_state(fri::RemoteState::kStop, 1);
  while (remote.cycle({}, true, std::chrono::milliseconds(500))) {
  }
  EXPECT_EQ(sim.wait(), 0);
  const std::vector<std::string> truth = read_lines(dir + "/truth.jsonl");
  ASSERT_EQ(truth.size(), 1u);
  EXPECT_THAT(truth[0], HasSubstr("\"reason\":\"link fault\""));
  // The silence outlasts the bridging; on a loaded machine a late answer before it can have
  // graded the link below BAD first. Either is the link's fault.
  EXPECT_THAT(truth[0], ::testing::AnyOf(HasSubstr("answers lost for longer than extrapolation"),
                                         HasSubstr("link quality below the stop threshold")));
}

}  // namespace
}  // namespace seek

namespace seek {
namespace {

// The largest change of a frame's translation between two measurements.
double step_between(const fri::Frame& a, const fri::Frame& b) {
  return std::hypot(a[3] - b[3], a[7] - b[7], a[11] - b[11]);
}

// The first measurement of a session is the cell's real state (the arm parked above the
// target, at rest), and nothing on the wire jumps afterwards: the program moves the arm to each
// start, and back out of the hole, as a robot program would, within 250 mm/s.
TEST(SimProcess, TheFirstPacketIsTheCellsStateAndNoPeriodTeleports) {
  const std::string dir = testing::scratch_directory("SimProcess.FirstPacket");
  FriTestRemote remote;
  SimProcess sim({"--remote", "127.0.0.1:" + std::to_string(remote.port()), "--trials", "2",
                  "--start-centre", "0.0004,0", "--start-radius", "0", "-o", dir, "-q"});
  ASSERT_TRUE(remote.cycle());
  const fri::Measurement first = remote.last();
  EXPECT_EQ(first.header.send_sequence, 1);
  const sim::Scene scene = sim::build_scene({});
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(measured(first)[i], scene.home[i], 1e-6) << i;
  for (std::size_t i = 0; i < first.commanded_cartesian_pose.size(); ++i)
    EXPECT_EQ(first.commanded_cartesian_pose[i], first.measured_cartesian_pose[i]) << i;
  EXPECT_EQ(first.interface.state, fri::State::kMonitor);
  EXPECT_EQ(first.estimated_external_wrench[2], 0.0f);

  double max_step = 0, max_commanded_step = 0;
  fri::Measurement previous = first;
  auto watch = [&](const fri::Measurement& m) {
    max_step = std::max(max_step,
                        step_between(m.measured_cartesian_pose, previous.measured_cartesian_pose));
    // The commanded pose is the program's in monitor mode (in command mode it is the remote's
    // setpoint; leaving command mode, the hold takes over where the tool is).
    if (m.interface.state == fri::State::kMonitor &&
        previous.interface.state == fri::State::kMonitor)
      max_commanded_step =
          std::max(max_commanded_step,
                   step_between(m.commanded_cartesian_pose, previous.commanded_cartesian_pose));
    previous = m;
  };
  auto press = [&](const fri::Measurement& m, fri::Command& c) {
    watch(m);
    c.additional_wrench[2] = -10;
  };
  auto mirror = [&](const fri::Measurement& m, fri::Command&) { watch(m); };
  // Two trials: each pressed into the hole, so the program must lift the peg out to move on.
  for (int trial = 1; trial <= 2; ++trial) {
    ASSERT_TRUE(remote.until(
        [&](const fri::Measurement& m) {
          return FriTestRemote::program_state(m) == fri::ProgramState::kTrialReady &&
                 FriTestRemote::trial(m) == trial;
        },
        20000, mirror));
    remote.set_remote_state(fri::RemoteState::kReady, trial);
    ASSERT_TRUE(remote.until(
        [](const fri::Measurement& m) { return m.interface.state == fri::State::kCommand; }, 5000,
        mirror));
    remote.set_remote_state(fri::RemoteState::kRunning, trial);
    int cycles = 0;
    remote.until([&](const fri::Measurement&) { return ++cycles > 1500; }, 2000, press);
    remote.set_remote_state(fri::RemoteState::kDone, trial, fri::TrialOutcome::kSuccess);
    ASSERT_TRUE(remote.until(
        [](const fri::Measurement& m) { return m.interface.state == fri::State::kMonitor; }, 1000,
        mirror));
  }
  remote.set_remote_state(fri::RemoteState::kStop, 2);
  while (remote.cycle(mirror, true, std::chrono::milliseconds(500))) {
  }
  EXPECT_EQ(sim.wait(), 0);
  const double limit = 0.25 * 0.001 * 1.2;  // 250 mm/s over a 1 ms period, with the servo's lag
  EXPECT_LT(max_step, limit);
  EXPECT_LT(max_commanded_step, limit);
  EXPECT_GT(max_step, 0.25 * 0.001 * 0.5) << "the program moved the arm at speed";
  const std::vector<std::string> truth = read_lines(dir + "/truth.jsonl");
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_THAT(truth[1], HasSubstr("\"inserted\":true")) << "the second start was reached too";
}

}  // namespace
}  // namespace seek

namespace seek {
namespace {

// A part that cannot be built is refused at start, naming the field and the reason.
TEST(SimProcess, APartThatCannotBeBuiltIsRefusedNamingTheField) {
  struct Case {
    std::vector<std::string> args;
    std::string field, reason;
  };
  const std::vector<Case> cases = {
      {{"--hole-radius", "0.0049"}, "--hole-radius", "leaves no clearance"},
      {{"--peg-chamfer", "0.006"}, "--peg-chamfer", "wider than the peg's end"},
      {{"--hole-chamfer", "0.0055"}, "--hole-chamfer", "wider than the wall"},
      {{"--engagement-depth", "0.03"}, "--engagement-depth", "can never seat"},
      {{"--part", "h11-c11"}, "--part", "expected one of h9-d9, h7-g6, lead-in"},
      {{"--scene", "socket", "--valley-width", "0.008"}, "--valley-width", "valleys meet"},
      {{"--scene", "socket", "--part", "h7-g6"}, "--part", "one part, the Europlug"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> argv = {testing::binary("seek-sim"), "--catch-map", "/dev/null"};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const testing::ProcessResult r = testing::run_process(argv);
    EXPECT_EQ(r.exit_code, 2) << c.field;
    EXPECT_THAT(r.err, HasSubstr(c.field)) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.reason)) << r.err;
  }
}

// Every trial has a truth line, naming the part: one cut short by --duration says so.
TEST(SimProcess, ATrialCutShortByTheCampaignsEndHasATruthLineThatSaysSo) {
  const std::string dir = testing::scratch_directory("SimProcess.CutShort");
  FriTestRemote remote;
  SimProcess sim({"--remote", "127.0.0.1:" + std::to_string(remote.port()), "--trials", "0",
                  "--duration", "3", "--part", "lead-in", "-o", dir, "-q"});
  enter_command_mode(remote, 1);
  // Mirror the commanded pose until seek-sim stops sending.
  while (remote.cycle({}, true, std::chrono::milliseconds(500))) {
  }
  EXPECT_EQ(sim.wait(), 0);
  const std::vector<std::string> truth = read_lines(dir + "/truth.jsonl");
  ASSERT_EQ(truth.size(), 1u);
  EXPECT_THAT(truth[0], HasSubstr("\"reason\":\"campaign ended\""));
  EXPECT_THAT(truth[0], HasSubstr("\"part\":\"lead-in\""));
  EXPECT_THAT(truth[0], HasSubstr("\"catch_radius\":0.0013"));
}

}  // namespace
}  // namespace seek
