#include "services/fri/link_statistics.h"

#include <gtest/gtest.h>

namespace seek::fri {
namespace {

TEST(LinkStatistics, CountsAnswersLatencyJitterAndMisses) {
  LinkStatistics stats;
  for (int i = 0; i < 120; ++i) {
    const double t = 0.001 * i;
    stats.sent(static_cast<std::uint16_t>(i), t);
    if (i % 10 != 0) stats.answered(static_cast<std::uint16_t>(i), t + (i % 2 ? 0.00003 : 0.00005));
  }
  stats.sent(120, 0.12);  // closes packet 119
  const LinkSummary s = stats.summary();
  EXPECT_EQ(s.window, 99);
  EXPECT_NEAR(s.answer_rate, 0.9, 0.011);
  EXPECT_NEAR(s.miss_rate, 0.1, 0.011);
  EXPECT_EQ(s.miss_counter, 12u);  // every tenth of 0..119
  EXPECT_NEAR(s.jitter, 0.00002, 1e-9);
  EXPECT_GT(s.latency, 0.00003);
  EXPECT_LT(s.latency, 0.00005);
  EXPECT_EQ(grade(s, 0.001), Quality::kBad);
}

TEST(LinkStatistics, OnlyTheNewestPacketCanBeAnswered) {
  LinkStatistics stats;
  stats.sent(1, 0.0);
  stats.sent(2, 0.001);
  stats.answered(1, 0.0015);  // too late: 2 is out
  stats.sent(3, 0.002);
  EXPECT_EQ(stats.summary().answer_rate, 0.0f);
}

TEST(LinkStatistics, GradesAPerfectLink) {
  LinkStatistics stats;
  for (int i = 0; i < 200; ++i) {
    stats.sent(static_cast<std::uint16_t>(i), 0.001 * i);
    stats.answered(static_cast<std::uint16_t>(i), 0.001 * i + 0.00003);
  }
  EXPECT_EQ(grade(stats.summary(), 0.001), Quality::kPerfect);
  EXPECT_EQ(grade(LinkStatistics().summary(), 0.001), Quality::kBad);  // too early to tell
}

}  // namespace
}  // namespace seek::fri
