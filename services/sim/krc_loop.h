#pragma once
// seek-sim's KRC loop: each period one measurement out over FRI, the answer in, the controller
// and the robot program advanced. Two clocks:
//  - lockstep: the physics steps when the answer arrives, as fast as the remote answers (or
//    after `answer_timeout` without one); the link statistics run on simulated time, so a
//    campaign is immune to scheduling and reproducible;
//  - realtime: measurements leave on the wall-clock period (sleep to just before the deadline,
//    then spin), and an answer counts only if it reached the kernel (SO_TIMESTAMPNS) within a
//    period of its measurement leaving - however late this thread itself got to read it.
// Faults (fault_injection.h) act between the codec and the socket. Per period nothing
// allocates; the lateness samples are a preallocated ring.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include "services/fri/udp.h"
#include "services/sim/campaign.h"
#include "services/sim/fault_injection.h"

namespace seek::sim {

struct KrcLoopOptions {
  bool realtime = false;
  double answer_timeout = 0.02;  // lockstep: s of wall time to wait for an answer
  double duration = 0;           // s simulated, then stop (0: when the campaign ends)
};

// Figures of a whole run.
struct KrcLoopFigures {
  std::uint64_t periods = 0, answered = 0, missed = 0;
  std::uint64_t overruns = 0;  // realtime: periods the simulator itself fell a period behind
  // realtime: how late each measurement left against its deadline, s
  double lateness_p50 = 0, lateness_p99 = 0, lateness_p999 = 0, lateness_max = 0;
};

class KrcLoop {
 public:
  using Clock = std::chrono::steady_clock;

  KrcLoop(KrcController& krc, RobotProgram& program, fri::FriControllerSocket& socket,
          FaultInjector faults, KrcLoopOptions options);

  // One period. False once the campaign is over (and the remote had half a second of
  // simulated time to see it), or the duration is reached.
  bool period();
  // Trials finished since the last call, with this loop's link figures filled in.
  std::vector<TrialTruth> take_completed();
  KrcLoopFigures figures() const;
  double wall_seconds() const;

 private:
  double now() const;  // the link statistics' clock: simulated (lockstep) or wall (realtime)
  void wait_for_answer(std::uint16_t sequence, Clock::time_point sent_at, double sent_time);
  void watch_trial(const fri::Measurement& m);

  KrcController& krc_;
  RobotProgram& program_;
  fri::FriControllerSocket& socket_;
  FaultInjector faults_;
  KrcLoopOptions options_;
  Clock::time_point start_, deadline_, finished_at_;
  std::chrono::nanoseconds period_;
  std::uint16_t sequence_ = 0;
  fri::Measurement measurement_;
  fri::Command command_;
  bool answered_ = false;
  double answer_delay_ = 0;    // s the answer took (lockstep: the injected delay only)
  bool kernel_times_ = false;  // realtime: answers carry the kernel's arrival time
  std::int64_t sent_ns_ = 0;   // when this period's measurement left (CLOCK_REALTIME)
  std::array<std::uint8_t, fri::kMeasurementSize> out_{};
  std::array<std::uint8_t, 2048> in_{};
  double linger_ = 0;
  KrcLoopFigures figures_;
  std::vector<float> lateness_;  // ring of the newest samples, s
  std::size_t lateness_next_ = 0;
  bool lateness_full_ = false;
  // The trial under way, as the wire saw it.
  double command_time_ = 0;
  TrialLink link_;
  bool have_last_ = false;
  fri::Frame last_measured_{}, last_commanded_{};
  fri::State last_state_ = fri::State::kMonitor;
  std::uint64_t bridged_before_ = 0, faults_before_ = 0;
};

}  // namespace seek::sim
