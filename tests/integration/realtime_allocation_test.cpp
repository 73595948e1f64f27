// The 1 kHz cycle allocates nothing: the heap operations of the cycle's thread are counted
// (tests/support/allocation_guard.h) over seek-agent's production cycle (FriCycle over
// RealTimeIo, with the plan client planning in-process on its own thread, the flight recorder
// and the telemetry hand-off) from the first measurement to the trial's outcome. Under
// AddressSanitizer, which owns malloc, the operator new count remains, and Eigen's own guard
// where no other thread plans.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <filesystem>
#include <thread>
#include <vector>

#include "robot_agent/agent/config.h"
#include "robot_agent/agent/fri_cycle.h"
#include "robot_agent/agent/latest_value.h"
#include "robot_agent/agent/plan_client.h"
#include "robot_agent/agent/realtime_io.h"
#include "robot_agent/agent/telemetry_publisher.h"
#include "services/fri/packets.h"
#include "services/planner/convert/skill_convert.h"
#include "tests/support/allocation_guard.h"
#include "tests/support/control_loop.h"
#include "tests/support/example_skill.h"
#include "tests/support/process.h"

namespace seek::control {
namespace {

using seek::testing::AllocationGuard;

// The guard can fail: what allocates or frees under it is counted, a vector as well as an
// Eigen matrix, and a free of memory allocated before it.
TEST(RealTime, TheAllocationCountSeesAllocationsAndFrees) {
  {
    AllocationGuard guard;
    std::vector<double> v(100, 1.0);
    EXPECT_EQ(v.size(), 100u);
    EXPECT_EQ(guard.release(), 1);  // the vector's allocation; its free comes after release
  }
#if !defined(EIGEN_RUNTIME_NO_MALLOC) || defined(NDEBUG)  // else Eigen's guard would abort here
  {
    AllocationGuard guard;
    const Eigen::VectorXd e = Eigen::VectorXd::Ones(100);
    EXPECT_GE(guard.release(), 1) << e.sum();
  }
#endif
  auto* before = new std::vector<int>(10);
  // The pointer escapes, so the compiler cannot elide the new and delete pair ([expr.new]):
  // with the counting functions in another translation unit, GCC's -O3 did.
  asm volatile("" : : "g"(before) : "memory");
  AllocationGuard guard;
  delete before;  // two frees: the buffer and the vector
  EXPECT_EQ(guard.release(), 2);
}

// The production cycle over a whole trial, its plans from the real plan client.
TEST(RealTime, TheProductionFriCycleAllocatesNothingOverAWholeTrial) {
  const std::string dir = seek::testing::scratch_directory("RealTime.FriCycle");
  v1::AgentConfig config;
  config.set_skill(seek::testing::example_skill_path());
  config.set_journal(dir + "/journal");
  config.mutable_trial()->set_trial_timeout(20);
  learn::Skill skill;
  const agent::AgentSettings settings = agent::settle(config, &skill);
  agent::PlanClientOptions options;  // in-process planning
  options.skill_message = convert::to_proto(skill);
  options.skill = skill;
  options.options = settings.config.plan();
  options.robot_id = "robot-rt";
  agent::PlanClient plans(std::move(options));

  agent::EventQueue events;
  agent::RecordingQueue recording;
  agent::FlightRecorder flight(5000);
  agent::LatencyHistogram latency;
  agent::RealTimeIo io(&plans, events, recording, &flight, latency);
  TrialRunner runner(settings.controller, settings.limits, settings.trial, io);
  agent::LatestValue<agent::StateSnapshot> hand_off;
  agent::FriCycle cycle(runner, latency, {}, &hand_off, &flight, nullptr, nullptr);
  // The telemetry thread takes the state while the cycle publishes it.
  std::atomic<bool> done{false};
  std::atomic<long> taken{0};
  std::thread telemetry([&] {
    agent::StateSnapshot s;
    while (!done) {
      if (hand_off.take(s)) ++taken;
    }
  });

  // The controller's side, in-process: one trial from 20 mm off the hole.
  sim::CampaignOptions campaign;
  campaign.trials = 1;
  campaign.start_centre = {-0.02, 0};
  campaign.start_radius = 0;
  sim::SimulationCell cell(sim::build_scene({}));
  sim::KrcController krc(cell, 0.001);
  sim::RobotProgram program(cell.scene(), campaign);
  std::array<std::uint8_t, fri::kMeasurementSize> in{};
  std::array<std::uint8_t, fri::kCommandSize> out{};
  fri::Measurement measurement, decoded;
  fri::Command command, answer;
  std::uint16_t sequence = 0;
  double time = 0;
  long heap_operations = 0, cycles = 0, running = 0;
  int outcomes = 0;
  fri::TrialOutcome outcome = fri::TrialOutcome::kNone;
  for (; cycles < 40000 && outcomes == 0; ++cycles) {
    krc.measure(&measurement, ++sequence, time);
    fri::encode(measurement, in);
    {
      // Eigen's allocations on this thread are malloc's, and counted; its own guard would also
      // stop the planning thread.
      AllocationGuard guard(/*eigen_guard=*/false);
      bool answered = false;
      if (fri::decode(in, &decoded) == fri::DecodeError::kNone && cycle.answer(decoded, &command)) {
        fri::encode(command, out);
        cycle.sent(20.0);
        answered = true;
      }
      heap_operations += guard.release();
      ASSERT_TRUE(answered) << "cycle " << cycles;
    }
    running += runner.phase() == Phase::kRunning;
    ASSERT_EQ(fri::decode(out, &answer), fri::DecodeError::kNone);
    time += 0.001;
    krc.advance(&answer, time - 0.0009);
    program.tick(krc);
    agent::AgentEvent event;  // the event thread's part, off the cycle
    while (events.pop(event)) {
      if (event.trial.kind == control::TrialEvent::Kind::kOutcome) {
        ++outcomes;
        outcome = event.trial.outcome;
      }
    }
    control::RecordingSample sample;
    while (recording.pop(sample)) {
    }
  }
  done = true;
  telemetry.join();
  EXPECT_EQ(heap_operations, 0) << "over " << cycles << " cycles";
  ASSERT_EQ(outcomes, 1) << "the trial ended within " << cycles << " cycles";
  EXPECT_GT(running, 1000) << "the plan ran: " << fri::to_string(outcome);
  EXPECT_GT(taken.load(), 0);
}

// The hole-found reflex's trigger, seating and the trial's success, on a pass that only the
// reflex seats (control_loop_test.cpp's chord beyond the catch radius).
TEST(RealTime, TheHoleFoundReflexAllocatesNothing) {
  sim::CampaignOptions campaign;
  campaign.trials = 1;
  campaign.start_centre = {-0.006, 0.0006};
  campaign.start_radius = 0;
  TrialSettings settings;
  settings.max_continuations = 0;
  seek::testing::ControlLoop loop(campaign, settings);
  auto plan = seek::testing::straight_plan(ToolVector(0.012, 0, 0, 0), 1.2);
  loop.io.offer(plan.get());
  long heap_operations = 0, seating = 0;
  for (int i = 0; i < 20000 && loop.outcomes() == 0; ++i) {
    loop.cycle_around([&](auto&& runner_cycle) {
      AllocationGuard guard;
      runner_cycle();
      heap_operations += guard.release();
    });
    seating += loop.runner.phase() == Phase::kSeating;
  }
  ASSERT_EQ(loop.outcomes(), 1);
  EXPECT_EQ(loop.io.outcome()->outcome, fri::TrialOutcome::kSuccess);
  EXPECT_EQ(loop.io.outcome()->triggers, 1);
  EXPECT_GT(seating, 10);
  EXPECT_EQ(heap_operations, 0);
}

}  // namespace
}  // namespace seek::control
