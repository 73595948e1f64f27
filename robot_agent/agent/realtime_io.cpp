#include "robot_agent/agent/realtime_io.h"

#include <algorithm>

namespace seek::agent {
namespace {

bool aborted(fri::TrialOutcome o) {
  return o != fri::TrialOutcome::kSuccess && o != fri::TrialOutcome::kPlanExhausted &&
         o != fri::TrialOutcome::kPlannerUnavailable && o != fri::TrialOutcome::kDryRun &&
         o != fri::TrialOutcome::kNone;
}

}  // namespace

void LatencyHistogram::add(double us) {
  ++cycles;
  max_us = std::max(max_us, us);
  const int bin = us < 0 ? 0 : us >= kBins ? kBins : static_cast<int>(us);
  ++bins[static_cast<size_t>(bin)];
}

LatencyHistogram::Summary LatencyHistogram::summary() const {
  Summary t;
  t.cycles = cycles;
  t.missed = missed;
  t.dropped = dropped;
  t.stale = stale;
  t.max_us = max_us;
  if (cycles == 0) return t;
  auto quantile = [&](double q) {
    const auto target = static_cast<std::uint64_t>(q * static_cast<double>(cycles - 1));
    std::uint64_t seen = 0;
    for (int b = 0; b <= kBins; ++b) {
      seen += bins[static_cast<size_t>(b)];
      if (seen > target) return static_cast<double>(b) + 0.5;
    }
    return static_cast<double>(kBins);
  };
  t.p50_us = quantile(0.5);
  t.p99_us = quantile(0.99);
  t.p999_us = quantile(0.999);
  return t;
}

void RealTimeIo::request_plan(const control::PlanRequest& r) {
  if (plans_) plans_->request(r);
}

control::ExecutablePlan* RealTimeIo::take_plan() { return plans_ ? plans_->take() : nullptr; }

bool RealTimeIo::planner_gave_up(int trial) { return !plans_ || plans_->gave_up(trial); }

void RealTimeIo::retire_plan(control::ExecutablePlan* plan) {
  if (plans_) plans_->retire(plan);
}

void RealTimeIo::event(const control::TrialEvent& e) {
  AgentEvent out;
  out.trial = e;
  if (e.kind == control::TrialEvent::Kind::kBegin) {
    latency_.reset();
  } else {
    out.timing = latency_.summary();
    // The last cycles of an aborted trial: the ring is frozen as it stands, not copied here.
    if (aborted(e.outcome) && flight_) {
      out.flight_record = flight_->freeze();
      out.flight_record_refused = !out.flight_record;
    }
  }
  events_.push(out);
}

}  // namespace seek::agent
