// The 1 kHz cycle allocates nothing: every operator new in this binary is counted, and the
// count must not change while the trial runner runs a plan, encodes and decodes FRI packets
// and hands the robot's state to the telemetry thread.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>

#include "robot_agent/agent/latest_value.h"
#include "robot_agent/agent/telemetry_publisher.h"
#include "robot_agent/fri/packets.h"
#include "tests/support/control_loop.h"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace seek::control {
namespace {

TEST(RealTime, TheControlCycleAllocatesNothing) {
  sim::CampaignOptions campaign;
  campaign.trials = 1;
  campaign.start_centre = {-0.02, 0};
  campaign.start_radius = 0;
  testing::ControlLoop loop(campaign, {});
  auto plan = testing::straight_plan(ToolVector(0.01, 0.004, 0, 0.05), 3.0);
  loop.io.offer(plan.get());
  for (int i = 0; i < 3000 && loop.runner.phase() != Phase::kRunning; ++i) loop.cycle();
  ASSERT_EQ(loop.runner.phase(), Phase::kRunning);

  // The cycle as seek-agent runs it: decode, runner, encode.
  std::array<std::uint8_t, fri::kMeasurementSize> in{};
  std::array<std::uint8_t, fri::kCommandSize> out{};
  fri::Measurement measurement;
  fri::Command command;
  // The telemetry thread takes the state while the cycle publishes it.
  agent::LatestValue<agent::StateSnapshot> hand_off;
  std::atomic<bool> done{false};
  std::atomic<long> taken{0};
  std::thread telemetry([&] {
    agent::StateSnapshot s;
    while (!done) {
      if (hand_off.take(s)) ++taken;
    }
  });
  agent::StateSnapshot snapshot;
  const long before = allocations.load();
  for (int i = 0; i < 2000; ++i) {
    loop.krc.measure(&measurement, ++loop.sequence, loop.time);  // (the simulator's side)
    fri::encode(measurement, in);
    const long agent_before = allocations.load();
    fri::Measurement decoded;
    ASSERT_EQ(fri::decode(in, &decoded), fri::DecodeError::kNone);
    const RobotState state = robot_state_of(decoded);
    loop.runner.cycle(state, 0.001, &command);
    command.header.reflected_sequence = decoded.header.send_sequence;
    fri::encode(command, out);
    snapshot.time = state.time;
    for (int k = 0; k < 4; ++k) snapshot.pose[k] = state.pose[k];
    snapshot.phase = static_cast<std::uint8_t>(loop.runner.phase());
    hand_off.publish(snapshot);
    ASSERT_EQ(allocations.load(), agent_before) << "cycle " << i << " allocated";
    loop.time += 0.001;
    loop.krc.advance(&command, loop.time);
    loop.program.tick(loop.krc);
  }
  done = true;
  telemetry.join();
  EXPECT_GT(taken.load(), 0);
  EXPECT_EQ(loop.runner.phase(), Phase::kRunning);
  EXPECT_GE(allocations.load(), before);  // the simulator side may allocate; it is not the agent
}

}  // namespace
}  // namespace seek::control
