// The 1 kHz cycle allocates nothing. Every heap allocation of this binary is counted (operator
// new, and malloc, calloc and realloc through glibc's __libc_* entry points, which is where
// Eigen's aligned allocations go), but only on the thread and in the span that arms the count:
// the agent's side of the cycle (decode, trial runner, encode, the state hand-off). Under
// AddressSanitizer, which owns malloc, the operator new count and Eigen's own guard
// (EIGEN_RUNTIME_NO_MALLOC, defined for all of seek's code; active where NDEBUG is not) remain.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>
#include <vector>

#include "robot_agent/agent/latest_value.h"
#include "robot_agent/agent/telemetry_publisher.h"
#include "robot_agent/fri/packets.h"
#include "tests/support/control_loop.h"

namespace {
thread_local bool counting = false;
std::atomic<long> allocations{0};

void count() {
  if (counting) ++allocations;
}

// Counts the allocations of the calling thread while alive; Eigen refuses heap allocation then.
class AllocationGuard {
 public:
  AllocationGuard() : start_(allocations.load()) {
    counting = true;
#ifdef EIGEN_RUNTIME_NO_MALLOC
    Eigen::internal::set_is_malloc_allowed(false);
#endif
  }
  ~AllocationGuard() { release(); }
  long release() {
    if (counting) {
      counting = false;
#ifdef EIGEN_RUNTIME_NO_MALLOC
      Eigen::internal::set_is_malloc_allowed(true);
#endif
    }
    return allocations.load() - start_;
  }

 private:
  long start_;
};
}  // namespace

#if !defined(__SANITIZE_ADDRESS__)
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
}
#endif

// Replacement allocation functions over malloc and free, as the standard allows; GCC's
// -Wmismatched-new-delete cannot see that the pair is replaced together.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
#if defined(__SANITIZE_ADDRESS__)
  count();  // otherwise malloc counts it
#endif
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace seek::control {
namespace {

// The guard can fail: what allocates under it is counted, a vector as well as an Eigen matrix.
TEST(RealTime, TheAllocationCountSeesAllocations) {
  AllocationGuard guard;
  std::vector<double> v(100, 1.0);
#if !defined(EIGEN_RUNTIME_NO_MALLOC) || defined(NDEBUG)  // else Eigen's guard would abort here
  const Eigen::VectorXd e = Eigen::VectorXd::Ones(100);
#endif
  EXPECT_GE(guard.release(), 1);
  EXPECT_EQ(v.size(), 100u);
}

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
  for (int i = 0; i < 2000; ++i) {
    loop.krc.measure(&measurement, ++loop.sequence, loop.time);  // (the simulator's side)
    fri::encode(measurement, in);
    AllocationGuard guard;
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
    ASSERT_EQ(guard.release(), 0) << "cycle " << i << " allocated";
    loop.time += 0.001;
    loop.krc.advance(&command, loop.time);
    loop.program.tick(loop.krc);
  }
  done = true;
  telemetry.join();
  EXPECT_GT(taken.load(), 0);
  EXPECT_EQ(loop.runner.phase(), Phase::kRunning);
}

}  // namespace
}  // namespace seek::control
