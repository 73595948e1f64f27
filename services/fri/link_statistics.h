#pragma once
// Link statistics as the KRC keeps them, over the last 100 measurements: the share answered in
// time (before the next measurement went out), their mean latency and jitter (the spread of
// latency), the share missed and a running count of misses. The controller grades the link
// quality from them. Real-time safe: a fixed ring, no allocation.

#include <array>
#include <cstdint>

#include "services/fri/packets.h"

namespace seek::fri {

struct LinkSummary {
  float answer_rate = 0;
  float latency = 0;  // s
  float jitter = 0;   // s, max - min latency in the window
  float miss_rate = 0;
  std::uint32_t miss_counter = 0;
  int window = 0;  // packets the figures cover (< 100 at start)
};

class LinkStatistics {
 public:
  static constexpr int kWindow = 100;

  // A measurement with this sequence number went out at `time` (s); the one before it is final.
  void sent(std::uint16_t sequence, double time);
  // A command reflecting `sequence` arrived at `time`. Only the newest measurement can be answered.
  void answered(std::uint16_t reflected_sequence, double time);

  LinkSummary summary() const;
  void reset();

 private:
  struct Entry {
    std::uint16_t sequence = 0;
    double sent = 0;
    bool answered = false;
    double latency = 0;
  };
  std::array<Entry, kWindow> ring_{};
  int count_ = 0;    // entries in use
  int newest_ = -1;  // index of the newest entry
  std::uint32_t misses_ = 0;
};

// How a controller grades the link from the statistics above. KUKA does not publish the KRC's
// thresholds (FRI.md); these are seek-sim's, and each is a seek-sim flag:
//  - PERFECT: nearly every answer in time (99.9 %), the mean latency and the jitter each within
//    a fifth of the period - the link a 1 ms remote on a dedicated NIC gives.
//  - OK: 95 % answered (5 misses in 100 periods, each bridged by extrapolation), mean latency
//    within half the period: the KRC still has half a period to interpolate.
//  - BAD: 80 % answered. UNACCEPTABLE below: the enumeration's own meaning is "no commanding".
// Answers that come after the next measurement went out count as misses.
struct LinkGrading {
  float perfect_answer_rate = 0.999f;
  float perfect_latency = 0.2f;  // of the period, mean and jitter
  float ok_answer_rate = 0.95f;
  float ok_latency = 0.5f;  // of the period, mean
  float bad_answer_rate = 0.80f;
};
Quality grade(const LinkSummary& link, double period, const LinkGrading& grading = {});
const char* to_string(Quality quality);  // "perfect", "ok", "bad", "unacceptable", "invalid"

}  // namespace seek::fri
