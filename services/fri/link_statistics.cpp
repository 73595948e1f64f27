#include "services/fri/link_statistics.h"

#include <algorithm>

namespace seek::fri {

void LinkStatistics::sent(std::uint16_t sequence, double time) {
  if (newest_ >= 0 && !ring_[static_cast<size_t>(newest_)].answered) ++misses_;
  newest_ = (newest_ + 1) % kWindow;
  ring_[static_cast<size_t>(newest_)] = {sequence, time, false, 0};
  count_ = std::min(count_ + 1, kWindow);
}

void LinkStatistics::answered(std::uint16_t reflected_sequence, double time) {
  if (newest_ < 0) return;
  Entry& entry = ring_[static_cast<size_t>(newest_)];
  if (entry.sequence != reflected_sequence || entry.answered) return;
  entry.answered = true;
  entry.latency = time - entry.sent;
}

LinkSummary LinkStatistics::summary() const {
  LinkSummary s;
  s.miss_counter = misses_;
  // The newest packet is still open: the figures cover the ones before it.
  const int closed = count_ - 1;
  s.window = std::max(closed, 0);
  if (closed <= 0) return s;
  int answered = 0;
  double sum = 0, low = 1e9, high = -1e9;
  for (int i = 1; i <= closed; ++i) {
    const Entry& e = ring_[static_cast<size_t>((newest_ - i + kWindow) % kWindow)];
    if (!e.answered) continue;
    ++answered;
    sum += e.latency;
    low = std::min(low, e.latency);
    high = std::max(high, e.latency);
  }
  s.answer_rate = static_cast<float>(answered) / static_cast<float>(closed);
  s.miss_rate = 1.0f - s.answer_rate;
  if (answered > 0) {
    s.latency = static_cast<float>(sum / answered);
    s.jitter = static_cast<float>(high - low);
  }
  return s;
}

void LinkStatistics::reset() { *this = LinkStatistics(); }

Quality grade(const LinkSummary& link, double period, const LinkGrading& g) {
  if (link.window < 10) return Quality::kBad;  // too early to tell
  const auto p = static_cast<float>(period);
  if (link.answer_rate >= g.perfect_answer_rate && link.latency <= g.perfect_latency * p &&
      link.jitter <= g.perfect_latency * p)
    return Quality::kPerfect;
  if (link.answer_rate >= g.ok_answer_rate && link.latency <= g.ok_latency * p) return Quality::kOk;
  if (link.answer_rate >= g.bad_answer_rate) return Quality::kBad;
  return Quality::kUnacceptable;
}

const char* to_string(Quality quality) {
  switch (quality) {
    case Quality::kPerfect:
      return "perfect";
    case Quality::kOk:
      return "ok";
    case Quality::kBad:
      return "bad";
    case Quality::kUnacceptable:
      return "unacceptable";
    case Quality::kInvalid:
      break;
  }
  return "invalid";
}

}  // namespace seek::fri
