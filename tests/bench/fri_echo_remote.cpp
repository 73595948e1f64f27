// An FRI remote that does nothing but answer at once: it mirrors the commanded pose and agrees
// to every trial, so seek-sim enters command mode and stays there. For measuring seek-sim's
// lockstep speed and real-time period jitter without the agent's work in the loop.
//
//   build/bin/fri_echo_remote --port 49938 &
//   build/bin/seek-sim --duration 60 --mode lockstep

#include <sched.h>
#include <sys/mman.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "tests/support/fri_test_remote.h"

int main(int argc, char** argv) {
  CLI::App app{"fri_echo_remote: answers every FRI measurement at once (a benchmark helper)"};
  int port = 49938;
  double idle_exit = 2.0;
  app.add_option("--port", port, "UDP port to listen on")->capture_default_str();
  app.add_option("--idle-exit", idle_exit, "Exit after this many seconds without a measurement")
      ->capture_default_str();
  bool realtime_priority = false;
  app.add_flag("--realtime-priority", realtime_priority,
               "SCHED_FIFO and locked memory (needs privileges)");
  CLI11_PARSE(app, argc, argv);
  if (realtime_priority) {
    sched_param priority{};
    priority.sched_priority = 79;
    if (sched_setscheduler(0, SCHED_FIFO, &priority) != 0 ||
        mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      std::fprintf(stderr, "fri_echo_remote: warning: no real-time priority\n");
    }
  }
  seek::testing::FriTestRemote remote(static_cast<std::uint16_t>(port));
  long answered = 0;
  const auto timeout = std::chrono::microseconds(static_cast<long>(idle_exit * 1e6));
  while (remote.cycle(
      [&](const seek::fri::Measurement& m, seek::fri::Command& c) {
        const int trial = seek::testing::FriTestRemote::trial(m);
        c.krl.ints[seek::fri::krl::kRemoteState] =
            static_cast<std::int32_t>(seek::fri::RemoteState::kReady);
        c.krl.ints[seek::fri::krl::kRemoteTrial] = trial;
      },
      true, timeout)) {
    ++answered;
  }
  std::printf("fri_echo_remote: answered %ld measurements\n", answered);
  return 0;
}
