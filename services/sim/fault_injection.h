#pragma once
// Faults seek-sim injects into its FRI link, to show how both ends survive them. Each fault
// has a stated expectation (services/sim/README.md "Fault injection"), which
// tests/integration/fault_injection_test.cpp checks against seek-agent:
//
//   loss:p=P                 measurements lost with probability P        bridged
//   burst:length=N,every=S   N measurements in a row lost every S s      bridged or graded down
//                            of command mode                              (N > 20 at 1 ms: stop)
//   delay:mean=S,jitter=S    answers arrive S (+- uniform jitter) late    graded down; an answer
//                                                                         later than the period
//                                                                         is missed
//   duplicate:p=P            measurements sent twice                     no effect (the copy is
//                                                                         dropped as stale)
//   reorder:p=P              a measurement held back behind the next     stale ones dropped
//   corrupt:p=P              a measurement's size, id, sequence or pose  dropped, bridged
//                            damaged
//   silence:at=S,for=S       the remote's answers gone S s into a        safe stop, journalled;
//                            trial's command mode, for S s, once         the next trial runs
//   wrong-id:p=P             an answer arrives with a wrong datagram id  dropped, bridged
//   wrong-size:p=P           an answer arrives truncated                 dropped, bridged
//
// The injector is seeded (the campaign seed): a lockstep campaign with faults is reproducible.
// Real-time safe per packet: no allocation.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "services/base/random.h"

namespace seek::sim {

struct FaultSpec {
  enum class Kind {
    kLoss,
    kBurst,
    kDelay,
    kDuplicate,
    kReorder,
    kCorrupt,
    kSilence,
    kWrongId,
    kWrongSize
  };
  Kind kind = Kind::kLoss;
  double probability = 0;       // per packet
  int length = 0;               // burst: measurements lost in a row
  double every = 0;             // burst: s of command mode between bursts
  double mean = 0, jitter = 0;  // delay, s
  double at = 0, duration = 0;  // silence: s into command mode, s long
  std::string text;             // as given, for the truth and the journal
};

// Parses one --fault value; throws InputError naming `where` and the field, and what is
// expected.
FaultSpec parse_fault(std::string_view text, const std::string& where = "--fault");
std::string_view to_string(FaultSpec::Kind kind);

class FaultInjector {
 public:
  FaultInjector() = default;
  FaultInjector(std::vector<FaultSpec> faults, std::uint64_t seed);
  bool empty() const { return faults_.empty(); }

  // Once per period, before the measurement goes out: the trial's time in command mode (0
  // outside it).
  void begin_period(double command_time, double period);

  // What to do with the encoded measurement about to go out: damage it in place (corrupt),
  // and how often to send it now (0: lost or held back; 2: duplicated). A measurement held
  // back (reorder) comes out of `held()` after the next one.
  int outgoing(std::span<std::uint8_t> measurement);
  // Whether the last outgoing() damaged the measurement: the remote cannot answer it as sent.
  bool damaged() const { return damaged_; }
  std::span<const std::uint8_t> held();  // empty unless a held-back measurement is due

  // An answer received: damage it in place (wrong id or size; returns the size to decode) and
  // the s of delay its arrival gets; a negative delay means it never arrives (silence).
  std::size_t incoming(std::span<std::uint8_t> answer, std::size_t size, double* delay);

  // Faults that acted so far.
  std::uint64_t injected() const { return injected_; }
  const std::string& description() const { return description_; }

 private:
  bool chance(double p) { return p > 0 && random_.uniform() < p; }

  std::vector<FaultSpec> faults_;
  Random random_{1};
  std::string description_;
  double command_time_ = 0, period_ = 0.001;
  int burst_left_ = 0;
  bool silence_started_ = false, silence_over_ = false;
  double next_burst_ = 0;
  std::vector<std::uint8_t> held_, due_;  // sized at construction
  bool holding_ = false, due_ready_ = false, damaged_ = false;
  std::uint64_t injected_ = 0;
};

}  // namespace seek::sim
