#include "services/planner/plan/planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "services/base/error.h"
#include "services/planner/learn/gaussian.h"
#include "services/planner/plan/paths.h"
#include "tests/support/skills.h"

namespace seek::plan {
namespace {

using ::testing::HasSubstr;

PlanRequest tshix_request(int samples, std::uint64_t seed = 1) {
  PlanRequest request;
  TshixOptions options;
  options.samples = samples;
  request.planner = options;
  request.seed = seed;
  return request;
}

void expect_valid_timing(const SearchPlan& plan, double speed, double period) {
  ASSERT_GT(plan.t.size(), 1);
  EXPECT_EQ(plan.t[0], 0.0);
  for (Eigen::Index i = 1; i < plan.t.size(); ++i) {
    const double dt = plan.t[i] - plan.t[i - 1];
    ASSERT_GT(dt, 0) << i;
    EXPECT_LE(dt, period + 1e-12);
    EXPECT_LE((plan.pose.row(i) - plan.pose.row(i - 1)).norm() / dt, speed * (1 + 1e-9)) << i;
  }
  EXPECT_TRUE(plan.pose.allFinite());
  EXPECT_TRUE(plan.feed_forward.allFinite());
}

TEST(Planner, TshixPlanStartsAtTheOriginAndMovesLikeTheDemonstrator) {
  const learn::Skill skill = testing::planar_skill();
  const SearchPlan plan = make_plan(skill, tshix_request(300));
  EXPECT_EQ(plan.pose.row(0), Eigen::RowVector2d(0, 0));
  expect_valid_timing(plan, skill.timing.moving_speed_median, skill.timing.sample_period);
  EXPECT_EQ(plan.skill_id, skill.id);
  EXPECT_GT(plan.statistics.itinerary_length, 0.1);
  EXPECT_GT(plan.statistics.path_length, 0.5 * plan.statistics.itinerary_length);
  EXPECT_NEAR(plan.statistics.duration, plan.t[plan.t.size() - 1], 1e-12);
  EXPECT_GT(plan.statistics.ergodic_metric, 0);
  EXPECT_LT(plan.statistics.ergodic_metric, 0.1);
}

TEST(Planner, EveryWaypointCarriesTheConditionalMeanWrench) {
  const learn::Skill skill = testing::planar_skill();
  const SearchPlan plan = make_plan(skill, tshix_request(100));
  const learn::GaussianConditional conditional(skill.dynamics.joint.components[0], 2);
  for (Eigen::Index i : {Eigen::Index{0}, Eigen::Index{50}, plan.t.size() - 2, plan.t.size() - 1}) {
    const Eigen::VectorXd velocity =
        i + 1 < plan.t.size()
            ? Eigen::VectorXd((plan.pose.row(i + 1) - plan.pose.row(i)).transpose() /
                              (plan.t[i + 1] - plan.t[i]))
            : Eigen::VectorXd::Zero(2);
    EXPECT_LT(
        (plan.feed_forward.row(i).transpose() - conditional.mean(velocity)).cwiseAbs().maxCoeff(),
        1e-9)
        << i;
  }
  // Friction-like: the wrench points along the motion.
  const Eigen::Index mid = plan.t.size() / 2;
  const Eigen::VectorXd motion = (plan.pose.row(mid + 1) - plan.pose.row(mid)).transpose();
  EXPECT_GT(plan.feed_forward.row(mid).dot(motion.transpose()), 0);
}

TEST(Planner, WithoutFeedForwardTheWrenchIsZero) {
  PlanRequest request = tshix_request(100);
  request.feed_forward = false;
  const SearchPlan plan = make_plan(testing::planar_skill(), request);
  EXPECT_TRUE(plan.feed_forward.isZero(0.0));
  EXPECT_EQ(plan.feed_forward.cols(), 2);
}

TEST(Planner, SameSkillRequestAndSeedGiveTheSamePlan) {
  const learn::Skill skill = testing::socket_skill();
  const SearchPlan a = make_plan(skill, tshix_request(200, 7));
  const SearchPlan b = make_plan(skill, tshix_request(200, 7));
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.pose, b.pose);
  EXPECT_EQ(a.statistics.ergodic_metric, b.statistics.ergodic_metric);
  const SearchPlan c = make_plan(skill, tshix_request(200, 8));
  EXPECT_NE(a.pose.rows() == c.pose.rows() ? (a.pose - c.pose).norm() : 1.0, 0.0);
}

TEST(Planner, ThreeDimensionalSearchScalesRotations) {
  const learn::Skill skill = testing::socket_skill();
  const SearchPlan plan = make_plan(skill, tshix_request(600));
  EXPECT_EQ(plan.pose.cols(), 3);
  // Speed is measured with rotations as arcs of 1 cm radius.
  const Eigen::Vector3d scale(1, 1, skill.rotation_length_scale);
  for (Eigen::Index i = 1; i < plan.t.size(); ++i) {
    const double step =
        (plan.pose.row(i) - plan.pose.row(i - 1)).transpose().cwiseProduct(scale).norm();
    ASSERT_LE(step / (plan.t[i] - plan.t[i - 1]), skill.timing.moving_speed_median * (1 + 1e-9));
  }
  EXPECT_GT(plan.pose.col(2).cwiseAbs().maxCoeff(), 0.1);  // it does rotate
  EXPECT_EQ(plan.feed_forward.cols(), 0);                  // no wrench components
}

TEST(Planner, DegenerateCoordinatesNeverMove) {
  learn::Skill skill = testing::socket_skill();
  for (learn::GaussianComponent& c : skill.exploration.mixture.components) {
    c.covariance.row(2).setZero();
    c.covariance.col(2).setZero();
    c.mean[2] = 0;
  }
  skill.exploration.degenerate = {Channel::kRz};
  for (const PlannerOptions& planner :
       {PlannerOptions{TshixOptions{}}, PlannerOptions{SpiralOptions{}},
        PlannerOptions{RandomWalkOptions{}}}) {
    PlanRequest request;
    request.planner = planner;
    const SearchPlan plan = make_plan(skill, request);
    EXPECT_TRUE((plan.pose.col(2).array() == 0.0).all()) << planner_name(planner);
  }
}

TEST(Planner, AContinuationStartsWhereItIsTold) {
  PlanRequest request = tshix_request(100);
  request.start = Eigen::Vector2d(0.01, -0.005);
  const SearchPlan plan = make_plan(testing::planar_skill(), request);
  EXPECT_EQ(plan.pose.row(0), request.start.transpose());
}

TEST(Planner, RequestedDurationIsMet) {
  PlanRequest request = tshix_request(100);
  request.timing.duration = 60;
  const SearchPlan plan = make_plan(testing::planar_skill(), request);
  EXPECT_NEAR(plan.statistics.duration, 60, 1e-9);
}

TEST(Planner, BaselinesMakeValidPlans) {
  const learn::Skill skill = testing::planar_skill();
  for (const PlannerOptions& planner :
       {PlannerOptions{SpiralOptions{}}, PlannerOptions{RandomWalkOptions{}}}) {
    PlanRequest request;
    request.planner = planner;
    const SearchPlan plan = make_plan(skill, request);
    EXPECT_EQ(plan.pose.row(0), Eigen::RowVector2d(0, 0)) << planner_name(planner);
    expect_valid_timing(plan, skill.timing.moving_speed_median, skill.timing.sample_period);
    EXPECT_GT(plan.statistics.path_length, 0.05);
  }
}

struct RequestError {
  std::string where, detail;
  bool limit = false;
};

RequestError request_error(const learn::Skill& skill, const PlanRequest& request) {
  try {
    make_plan(skill, request);
  } catch (const LimitError& e) {
    return {e.where(), e.detail(), true};
  } catch (const InputError& e) {
    return {e.where(), e.detail(), false};
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

TEST(Planner, BadRequestsNameTheField) {
  const learn::Skill skill = testing::planar_skill();
  struct Case {
    PlanRequest request;
    std::string where;
    std::string detail;
    bool limit;
  };
  std::vector<Case> cases;
  cases.push_back({tshix_request(1), "tshix.samples", "is too few", false});
  cases.push_back({tshix_request(kMaxTshixSamples + 1), "tshix.samples", "above the limit", true});
  PlanRequest even = tshix_request(100);
  std::get<TshixOptions>(even.planner).smoothing_window = 6;
  cases.push_back({even, "tshix.smoothing_window", "positive odd number", false});
  PlanRequest wide = tshix_request(3);
  std::get<TshixOptions>(wide.planner).smoothing_window = 7;
  cases.push_back({wide, "tshix.smoothing_window", "longer than the 4 points", false});
  PlanRequest negative_speed = tshix_request(100);
  negative_speed.timing.speed = -0.01;
  cases.push_back({negative_speed, "timing.speed", "must be a positive speed", false});
  PlanRequest both = tshix_request(100);
  both.timing.speed = 0.01;
  both.timing.duration = 10;
  cases.push_back({both, "timing.duration", "not both", false});
  PlanRequest zero_period = tshix_request(100);
  zero_period.timing.period = 1e-6;
  cases.push_back({zero_period, "timing.period", "between 0.0001 and 1 s", false});
  PlanRequest tiny_period = tshix_request(20000);
  tiny_period.timing.period = 1e-4;
  tiny_period.timing.speed = 1e-4;
  cases.push_back({tiny_period, "timing.period", "above the limit", true});
  PlanRequest short_duration = tshix_request(100);
  short_duration.timing.duration = 0.5;
  cases.push_back({short_duration, "timing.duration", "too short", false});
  PlanRequest bad_start = tshix_request(100);
  bad_start.start = Eigen::Vector3d::Zero();
  cases.push_back({bad_start, "start", "expected 2", false});
  for (const Case& c : cases) {
    const RequestError e = request_error(skill, c.request);
    EXPECT_EQ(e.where, c.where) << e.detail;
    EXPECT_THAT(e.detail, HasSubstr(c.detail)) << e.where;
    EXPECT_EQ(e.limit, c.limit) << e.where << ": " << e.detail;
  }
}

// ---- search at a sweep width ----

PlanRequest at_sweep_width(PlannerOptions planner, double width = 0.0013) {
  PlanRequest request;
  request.planner = std::move(planner);
  request.seed = 5;
  request.sweep_width = width;
  return request;
}

TEST(Planner, CoverageSpiralsOutFromTheModeOneSweepWidthApart) {
  const learn::Skill skill = testing::planar_skill();
  const SearchPlan plan = make_plan(skill, at_sweep_width(CoverageOptions{}));
  expect_valid_timing(plan, skill.timing.moving_speed_median, skill.timing.sample_period);
  EXPECT_EQ(plan.pose.row(0), Eigen::RowVector2d(0, 0));  // the transit from the start is in it
  // Every point of the distribution's 2-sigma ellipse lies within W / 2 of the path (plus the
  // 1 ms waypoint spacing): no gaps between the turns.
  const PlaneEllipse e = plane_ellipse(skill, "test");
  const learn::PreparedGaussian gaussian(skill.exploration.mixture.components[0].mean,
                                         skill.exploration.mixture.components[0].covariance);
  int inside = 0, covered = 0;
  for (int k = 0; k < 625; ++k) {
    const Eigen::Vector2d grid(k % 25 - 12, k / 25 - 12);
    const Eigen::Vector2d x = e.centre + grid * (2.2 * e.sigma_major / 12);
    if (gaussian.mahalanobis_squared(x) > 4) continue;
    ++inside;
    const double nearest = (plan.pose.rowwise() - x.transpose()).rowwise().norm().minCoeff();
    covered += nearest <= 0.0013 / 2 + 1e-4;
  }
  ASSERT_GT(inside, 50);
  EXPECT_EQ(covered, inside);
  // It reaches out to the 99 % ellipse, and forecasts about that much.
  EXPECT_GT(plan.statistics.forecast.covered_mass, 0.96);
  EXPECT_LE(plan.statistics.forecast.covered_mass, 1.0);
  // Mode first: half the mass is found within the first third of the plan.
  const DetectionForecast& f = plan.statistics.forecast;
  const auto third = static_cast<Eigen::Index>(f.time.size() / 3);
  EXPECT_GT(f.found[third], 0.5);
  // Deterministic: the same request, the same plan.
  const SearchPlan again = make_plan(skill, at_sweep_width(CoverageOptions{}));
  EXPECT_EQ(plan.pose, again.pose);
  EXPECT_EQ(plan.statistics.forecast.found, again.statistics.forecast.found);
}

TEST(Planner, CoverageFindsMoreBySameTimeThanThePapersTshix) {
  const learn::Skill skill = testing::planar_skill();
  PlanRequest paper = tshix_request(300, 5);
  paper.sweep_width = 0.0013;
  const SearchPlan tshix = make_plan(skill, paper);
  const SearchPlan coverage = make_plan(skill, at_sweep_width(CoverageOptions{}));
  // P(found) of the coverage plan by the time the TSHIX plan ends, against TSHIX's at its end.
  const DetectionForecast& f = coverage.statistics.forecast;
  const double end = tshix.statistics.duration;
  Eigen::Index i = 0;
  while (i + 1 < f.time.size() && f.time[i + 1] <= end) ++i;
  EXPECT_GT(f.found[i], tshix.statistics.forecast.covered_mass);
}

TEST(Planner, TshixAtASweepWidthSamplesAsDenselyAsTheWidthNeeds) {
  const learn::Skill skill = testing::planar_skill();
  TshixOptions options;
  options.at_sweep_width = true;
  const SearchPlan wide = make_plan(skill, at_sweep_width(options, 0.004));
  const SearchPlan narrow = make_plan(skill, at_sweep_width(options, 0.002));
  // Half the width: four times the samples, about twice the path.
  EXPECT_NEAR(tshix_samples_for_sweep_width(skill, 0.002),
              4 * tshix_samples_for_sweep_width(skill, 0.004), 3);
  EXPECT_GT(narrow.statistics.path_length, 1.6 * wide.statistics.path_length);
  // Denser finds more; a tour's legs are not evenly spaced, so it leaves gaps a spiral does not.
  EXPECT_GT(narrow.statistics.forecast.covered_mass, wide.statistics.forecast.covered_mass);
  EXPECT_GT(narrow.statistics.forecast.covered_mass, 0.7);
}

TEST(Planner, OptimalEffortErgodicTracksStonesAllocation) {
  const learn::Skill skill = testing::planar_skill();
  ErgodicOptions options;
  options.optimal_effort = true;
  options.iterations = 30;
  const SearchPlan plan = make_plan(skill, at_sweep_width(options));
  expect_valid_timing(plan, skill.timing.moving_speed_median, skill.timing.sample_period);
  ErgodicOptions plain = options;
  plain.optimal_effort = false;
  const SearchPlan prior = make_plan(skill, at_sweep_width(plain));
  // The same length, a different target: phi* is flatter than the prior and cut off at its
  // budget's ellipse, so the plans differ; the statistics still score against the prior.
  EXPECT_NEAR(plan.statistics.path_length, prior.statistics.path_length,
              0.1 * prior.statistics.path_length);
  EXPECT_NE(plan.pose.rows() == prior.pose.rows() ? (plan.pose - prior.pose).norm() : 1.0, 0.0);
  EXPECT_GT(plan.statistics.forecast.covered_mass, 0.1);
}

TEST(Planner, ASweepWidthOutsideItsRangeIsRefusedNamingTheField) {
  const learn::Skill skill = testing::planar_skill();
  auto field_of = [&](const PlanRequest& request) {
    try {
      make_plan(skill, request);
    } catch (const InputError& e) {
      return e.where() + ": " + e.detail();
    }
    return std::string("accepted");
  };
  EXPECT_THAT(field_of(at_sweep_width(CoverageOptions{}, -0.001)), HasSubstr("sweep_width:"));
  EXPECT_THAT(field_of(at_sweep_width(CoverageOptions{}, std::nan(""))), HasSubstr("sweep_width:"));
  EXPECT_THAT(field_of(at_sweep_width(CoverageOptions{}, 0.5)),
              HasSubstr("wider than the distribution"));
  EXPECT_THAT(field_of(at_sweep_width(CoverageOptions{}, 0)), HasSubstr("is needed by coverage"));
  EXPECT_THAT(field_of(at_sweep_width(CoverageOptions{0.0, 0})), HasSubstr("coverage.mass"));
  ErgodicOptions effort;
  effort.optimal_effort = true;
  EXPECT_THAT(field_of(at_sweep_width(effort, 0)), HasSubstr("is needed by ergodic"));
}

}  // namespace
}  // namespace seek::plan
