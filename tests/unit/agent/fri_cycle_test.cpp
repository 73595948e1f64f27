// FriCycle's clock: the runner advances by the time that passed on the controller, the
// sequence gap times the period, not by one period per measurement it happened to answer
// (agent/fri_cycle.h). A realtime campaign's reflex once triggered 0.12 s "before" seek-sim saw
// the tool dip: 62 measurements the agent never saw had each cost its clock 2 ms.
#include "robot_agent/agent/fri_cycle.h"

#include <gtest/gtest.h>

namespace seek::agent {
namespace {

class NoPlans : public control::TrialIo {
 public:
  void request_plan(const control::PlanRequest&) override {}
  control::ExecutablePlan* take_plan() override { return nullptr; }
  bool planner_gave_up(int) override { return false; }
  void retire_plan(control::ExecutablePlan*) override {}
  void event(const control::TrialEvent&) override {}
  void record(const control::RecordingSample&) override {}
};

const double kPeriod = static_cast<double>(0.002f);  // as the wire carries it

fri::Measurement measurement(std::uint16_t sequence) {
  fri::Measurement m;
  m.header.send_sequence = sequence;
  m.interface.desired_command_period = 0.002f;
  return m;
}

class FriCycleTest : public ::testing::Test {
 protected:
  NoPlans io;
  control::TrialRunner runner{{}, {}, {}, io};
  LatencyHistogram latency;
  FriCycle cycle{runner, latency, {}, nullptr, nullptr, nullptr, nullptr};
  fri::Command out;
};

TEST_F(FriCycleTest, TheRunnersClockCountsTheMeasurementsItNeverSaw) {
  ASSERT_TRUE(cycle.answer(measurement(10), &out));
  EXPECT_DOUBLE_EQ(cycle.elapsed(), kPeriod);
  ASSERT_TRUE(cycle.answer(measurement(11), &out));
  EXPECT_DOUBLE_EQ(cycle.elapsed(), kPeriod);
  ASSERT_TRUE(cycle.answer(measurement(15), &out));  // 12, 13 and 14 never arrived
  EXPECT_DOUBLE_EQ(cycle.elapsed(), 4 * kPeriod);
  EXPECT_EQ(latency.missed, 3u);
  EXPECT_FALSE(cycle.answer(measurement(13), &out));  // late: dropped, the clock not moved back
  ASSERT_TRUE(cycle.answer(measurement(16), &out));
  EXPECT_DOUBLE_EQ(cycle.elapsed(), kPeriod);
}

TEST_F(FriCycleTest, TheGapCountsAcrossTheSequenceCountersWrap) {
  ASSERT_TRUE(cycle.answer(measurement(65534), &out));
  ASSERT_TRUE(cycle.answer(measurement(1), &out));  // 65535 and 0 never arrived
  EXPECT_DOUBLE_EQ(cycle.elapsed(), 3 * kPeriod);
}

}  // namespace
}  // namespace seek::agent
