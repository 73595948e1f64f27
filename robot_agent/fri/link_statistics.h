#pragma once
// Link statistics as the KRC keeps them, over the last 100 measurements: the share answered in
// time (before the next measurement went out), their mean latency and jitter (the spread of
// latency), the share missed and a running count of misses. The controller grades the link
// quality from them. Real-time safe: a fixed ring, no allocation.

#include <array>
#include <cstdint>

#include "robot_agent/fri/packets.h"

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

// seek-sim's grading of a link (the KRC's thresholds are not published): PERFECT with every
// packet answered within a fifth of the period, OK with 95 % answered, BAD with 80 %.
Quality grade(const LinkSummary& link, double period);

}  // namespace seek::fri
