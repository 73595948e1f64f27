// Success statistics: Wilson intervals and quantiles against scipy/numpy, grouping, filters
// and the errors of a bad request.

#include "services/records/statistics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "services/base/error.h"

namespace seek::records {
namespace {

using ::testing::HasSubstr;

TEST(Statistics, WilsonIntervalsMatchScipy) {
  // scipy.stats.binomtest(k, n).proportion_ci(method="wilson")
  struct Case {
    unsigned k, n;
    double low, high;
  };
  for (const Case& c :
       {Case{17, 20, 0.6395811352592431, 0.9476312541037835}, Case{0, 10, 0.0, 0.27753279986288926},
        Case{10, 10, 0.7224672001371109, 1.0},
        Case{1, 3, 0.06149194472039626, 0.7923403991979523}}) {
    const Interval ci = wilson_interval(c.k, c.n);
    EXPECT_NEAR(ci.low, c.low, 1e-12) << c.k << "/" << c.n;
    EXPECT_NEAR(ci.high, c.high, 1e-12) << c.k << "/" << c.n;
  }
  const Interval none = wilson_interval(0, 0);
  EXPECT_EQ(none.low, 0);
  EXPECT_EQ(none.high, 1);
}

TEST(Statistics, QuantilesMatchNumpy) {
  const std::vector<double> sorted = {1, 3, 5, 10};  // numpy.quantile: 1.6, 4.0, 8.5
  EXPECT_DOUBLE_EQ(quantile(sorted, 0.1), 1.6);
  EXPECT_DOUBLE_EQ(quantile(sorted, 0.5), 4.0);
  EXPECT_DOUBLE_EQ(quantile(sorted, 0.9), 8.5);
  EXPECT_EQ(quantile({}, 0.5), 0);
  EXPECT_EQ(quantile({7}, 0.9), 7);
}

TEST(Statistics, QuantilesOfCountsEqualQuantilesOfTheValues) {
  // 1, 1, 1, 3, 5, 5, 10 as counts; every q over a grid, and the edges.
  const std::vector<std::pair<double, std::uint64_t>> counts = {{1, 3}, {3, 1}, {5, 2}, {10, 1}};
  const std::vector<double> values = {1, 1, 1, 3, 5, 5, 10};
  for (double q = 0; q <= 1.0 + 1e-12; q += 0.05)
    EXPECT_DOUBLE_EQ(quantile_of_counts(counts, q), quantile(values, q)) << q;
  EXPECT_EQ(quantile_of_counts({}, 0.5), 0);
  EXPECT_EQ(quantile_of_counts({{7, 4}}, 0.9), 7);
}

v1::TrialRecord record(const std::string& robot, int trial, const std::string& planner,
                       unsigned samples, bool success, double tts, double finished) {
  v1::TrialRecord r;
  r.set_trial_id(robot + "/1/" + std::to_string(trial));
  r.set_robot_id(robot);
  r.set_campaign(1);
  r.set_trial(static_cast<unsigned>(trial));
  r.set_skill_id("abcdef0123456789");
  r.set_planner(planner);
  if (planner == "tshix" && samples) r.mutable_options()->mutable_tshix()->set_samples(samples);
  if (planner == "ergodic") r.mutable_options()->mutable_ergodic();
  r.set_success(success);
  r.set_outcome(success ? "success" : "plan exhausted");
  r.set_time_to_success(success ? tts : 0);
  r.set_max_force(10 + trial);
  r.set_finished_at(finished);
  return r;
}

TEST(Statistics, GroupsSortNumbersAsNumbersAndCountEveryOutcome) {
  std::vector<v1::TrialRecord> records;
  int trial = 0;
  for (unsigned samples : {500u, 100u, 0u}) {  // 0: the default, 300
    for (int i = 0; i < 4; ++i)
      records.push_back(record("r1", ++trial, "tshix", samples, i < 3, 2.0 * i + 1, 100));
  }
  records.push_back(record("r2", ++trial, "ergodic", 0, false, 0, 100));
  v1::StatsRequest request;
  request.add_group_by("planner");
  request.add_group_by("samples");
  const v1::StatsReply reply = summarise(records, request);
  ASSERT_EQ(reply.rows_size(), 4);
  EXPECT_EQ(reply.trials(), 13u);
  EXPECT_EQ(reply.rows(0).key(0), "ergodic");
  EXPECT_EQ(reply.rows(0).key(1), "-");
  EXPECT_EQ(reply.rows(1).key(1), "100");  // before 300 and 500, as numbers
  EXPECT_EQ(reply.rows(2).key(1), "300");
  EXPECT_EQ(reply.rows(3).key(1), "500");
  const v1::StatsRow& row = reply.rows(1);
  EXPECT_EQ(row.trials(), 4u);
  EXPECT_EQ(row.successes(), 3u);
  EXPECT_DOUBLE_EQ(row.success_rate(), 0.75);
  EXPECT_DOUBLE_EQ(row.time_to_success_median(), 3.0);  // of 1, 3, 5
  EXPECT_DOUBLE_EQ(row.time_to_success_mean(), 3.0);
  EXPECT_EQ(row.outcomes().at("success"), 3u);
  EXPECT_EQ(row.outcomes().at("plan exhausted"), 1u);
}

TEST(Statistics, FiltersSelectTrials) {
  std::vector<v1::TrialRecord> records = {record("r1", 1, "tshix", 100, true, 1, 100),
                                          record("r2", 2, "tshix", 300, true, 1, 200),
                                          record("r2", 3, "ergodic", 0, false, 0, 300)};
  v1::StatsRequest request;
  request.mutable_filter()->set_robot_id("r2");
  EXPECT_EQ(summarise(records, request).trials(), 2u);
  request.mutable_filter()->set_samples(300);
  EXPECT_EQ(summarise(records, request).trials(), 1u);
  request.Clear();
  request.mutable_filter()->set_since(200);
  request.mutable_filter()->set_until(300);
  EXPECT_EQ(summarise(records, request).trials(), 1u);
  request.Clear();
  request.mutable_filter()->set_skill_id("abcd");  // a prefix
  EXPECT_EQ(summarise(records, request).trials(), 3u);
  request.mutable_filter()->set_skill_id("ffff");
  const v1::StatsReply none = summarise(records, request);
  EXPECT_EQ(none.trials(), 0u);
  EXPECT_EQ(none.rows_size(), 0);
}

TEST(Statistics, UnknownOrRepeatedKeysAreNamed) {
  v1::StatsRequest request;
  request.add_group_by("planner");
  request.add_group_by("colour");
  try {
    validate(request);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(
        std::string(e.what()),
        HasSubstr("group_by[1]: unknown key 'colour'; expected one of label, skill, planner"));
  }
  request.set_group_by(1, "planner");
  EXPECT_THROW(validate(request), InputError);
}

}  // namespace
}  // namespace seek::records

namespace seek::records {
namespace {

// Binomial(20, 1/2): P(B <= 5) = 0.0207, P(B <= 6) = 0.0577, so the ranks are 6 and 15.
TEST(MedianInterval, OrderStatisticsOfTheBinomial) {
  std::vector<double> twenty(20);
  for (int i = 0; i < 20; ++i) twenty[static_cast<std::size_t>(i)] = i + 1;
  const auto interval = median_interval(twenty);
  ASSERT_TRUE(interval);
  EXPECT_EQ(interval->low, 6);
  EXPECT_EQ(interval->high, 15);
  const auto six = median_interval({1, 2, 3, 4, 5, 6});  // P(B = 0) = 1/64
  ASSERT_TRUE(six);
  EXPECT_EQ(six->low, 1);
  EXPECT_EQ(six->high, 6);
  EXPECT_FALSE(median_interval({1, 2, 3, 4, 5}));  // 1/32 > 0.025: no 95 % interval
}

}  // namespace
}  // namespace seek::records
