#pragma once
// A minimal FRI remote for tests and benchmarks: it answers each measurement, mirroring the
// commanded pose unless a test says otherwise. It is not seek-agent; it lets tests drive the
// controller side byte for byte.

#include <chrono>
#include <functional>

#include "services/fri/handshake.h"
#include "services/fri/udp.h"

namespace seek::testing {

class FriTestRemote {
 public:
  using Respond = std::function<void(const fri::Measurement&, fri::Command&)>;

  explicit FriTestRemote(std::uint16_t port = 0) : socket_("127.0.0.1", port) {}
  std::uint16_t port() const { return socket_.port(); }

  // Waits for a measurement; answers it (unless `answer` is false) with a mirroring Cartesian
  // impedance command that `respond` may change. False on timeout.
  bool cycle(const Respond& respond = {}, bool answer = true,
             std::chrono::microseconds timeout = std::chrono::seconds(5)) {
    if (!socket_.receive(&last_, timeout)) return false;
    if (!answer) return true;
    fri::Command c;
    c.header.send_sequence = ++sequence_;
    c.header.reflected_sequence = last_.header.send_sequence;
    c.flags = fri::flags::kCartesianImpedance;
    c.cartesian_pose = last_.commanded_cartesian_pose;
    c.cartesian_stiffness = {1000, 1000, 10, 50, 50, 50};
    c.cartesian_damping = {0.7f, 0.7f, 0.7f, 0.7f, 0.7f, 0.7f};
    c.krl = krl_;
    if (respond) respond(last_, c);
    krl_ = c.krl;  // the remote's KRL state persists unless changed
    socket_.send(c);
    return true;
  }

  // Cycles until `done` holds for the last measurement (true) or `limit` cycles pass (false).
  bool until(const std::function<bool(const fri::Measurement&)>& done, int limit,
             const Respond& respond = {}) {
    for (int i = 0; i < limit; ++i) {
      if (!cycle(respond)) return false;
      if (done(last_)) return true;
    }
    return false;
  }

  void set_remote_state(fri::RemoteState state, int trial,
                        fri::TrialOutcome outcome = fri::TrialOutcome::kNone) {
    krl_.ints[fri::krl::kRemoteState] = static_cast<std::int32_t>(state);
    krl_.ints[fri::krl::kRemoteTrial] = trial;
    krl_.ints[fri::krl::kOutcome] = static_cast<std::int32_t>(outcome);
  }

  const fri::Measurement& last() const { return last_; }
  static fri::ProgramState program_state(const fri::Measurement& m) {
    return static_cast<fri::ProgramState>(m.krl.ints[fri::krl::kProgramState]);
  }
  static int trial(const fri::Measurement& m) { return m.krl.ints[fri::krl::kTrial]; }

 private:
  fri::FriRemoteSocket socket_;
  fri::Measurement last_;
  fri::KrlData krl_{};
  std::uint16_t sequence_ = 0;
};

}  // namespace seek::testing
