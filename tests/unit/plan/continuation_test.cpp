// The Bayesian continuation's posterior against a case worked by hand, the detection table, and
// plans of a density given with the request (plan/continuation.h, plan/density.h).
#include "services/planner/plan/continuation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "services/base/error.h"
#include "services/base/files.h"
#include "services/planner/plan/ergodic_metric.h"
#include "services/planner/plan/planner.h"
#include "tests/support/skills.h"

namespace seek::plan {
namespace {

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

learn::Skill line_skill(double sigma) {
  learn::Skill skill;
  skill.id = "line";
  skill.motion = {Channel::kX};
  skill.exploration.mixture.components.push_back(
      {1.0, Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Constant(1, 1, sigma * sigma)});
  return skill;
}

// A pass right over a point catches with 0.8, one 0.1 mm off with 0 (a sharp catch).
DetectionModel sharp(double p) {
  return DetectionModel({0.0, 1e-4}, {0.005}, (Eigen::MatrixXd(1, 2) << p, 0.0).finished());
}

// Prior N(0, 1 cm^2) over a line; the search swept [0, 1 cm] once and did not find the hole.
// Over the swept span the belief is multiplied by 1 - 0.8, elsewhere unchanged:
//   P(x in [0, 1 cm] | not found) = 0.2 q / (1 - 0.8 q),  q = Phi(1) - Phi(0).
TEST(NonDetectionPosterior, OneSweepOnALineWorkedByHand) {
  const double sigma = 0.01;
  const learn::Skill skill = line_skill(sigma);
  TravelledPath path;
  path.t = Eigen::VectorXd::LinSpaced(201, 0, 2);
  path.pose = Eigen::VectorXd::LinSpaced(201, 0, sigma);
  // 70 cells of 1 mm over +-3.5 sigma: cell edges fall on 0 and 1 cm.
  const Posterior posterior =
      non_detection_posterior(skill, skill.exploration.mixture, {path}, sharp(0.8), {70, 20, 3.5});
  const DensityGrid& grid = posterior.grid;
  ASSERT_EQ(grid.mass.size(), 70);
  double swept = 0, total = 0;
  for (Eigen::Index i = 0; i < grid.mass.size(); ++i) {
    const double x = grid.centre(i)[0];
    total += grid.mass[i];
    if (x > 0 && x < sigma) swept += grid.mass[i];
  }
  const double q = normal_cdf(1) - normal_cdf(0);
  const double within_grid = normal_cdf(3.5) - normal_cdf(-3.5);
  EXPECT_NEAR(total, 1.0, 1e-12);
  // The sweep would have found the hole with 0.8 q of the prior's mass on the grid, plus the
  // ends: P falls from 0.8 to 0 over the 0.1 mm reach beyond 0 and 1 cm, a triangle of area
  // 0.8 * 0.05 mm at the density there (phi(0) and phi(1) per sigma).
  const auto phi = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI); };
  const double ends = 0.8 * 0.5 * (1e-4 / sigma) * (phi(0) + phi(1));
  EXPECT_NEAR(posterior.found_probability, (0.8 * q + ends) / within_grid, 2e-4);
  EXPECT_NEAR(swept, 0.2 * q / (within_grid - 0.8 * q), 2e-3);
  // Outside the sweep the posterior is the prior, rescaled by the same normaliser.
  const Eigen::Index left = 10;  // the cell [-2.5 cm, -2.4 cm]
  const double prior_left = normal_cdf(-2.4) - normal_cdf(-2.5);
  EXPECT_NEAR(grid.mass[left], prior_left / (within_grid - 0.8 * q), 1e-4);
}

TEST(NonDetectionPosterior, APassTwiceMultipliesTwice) {
  const learn::Skill skill = line_skill(0.01);
  TravelledPath path;
  path.t = Eigen::VectorXd::LinSpaced(101, 0, 1);
  path.pose = Eigen::VectorXd::LinSpaced(101, 0, 0.01);
  const DensityGrid once =
      non_detection_posterior(skill, skill.exploration.mixture, {path}, sharp(0.5), {70, 8, 3.5})
          .grid;
  const DensityGrid twice = non_detection_posterior(skill, skill.exploration.mixture, {path, path},
                                                    sharp(0.5), {70, 8, 3.5})
                                .grid;
  const Eigen::Index swept = 40, away = 10;  // cells [0.5, 0.6] cm and [-2.5, -2.4] cm
  EXPECT_NEAR(once.mass[swept] / once.mass[away] / (twice.mass[swept] / twice.mass[away]), 2.0,
              0.05);
}

TEST(NonDetectionPosterior, NothingTravelledIsThePrior) {
  const learn::Skill skill = testing::planar_skill();
  const Posterior posterior =
      non_detection_posterior(skill, skill.exploration.mixture, {}, sharp(0.9), {32, 2, 3.5});
  EXPECT_NEAR(posterior.found_probability, 0.0, 1e-12);
  const DensityGrid& grid = posterior.grid;
  const learn::GaussianMixture m = grid_mixture(grid);
  EXPECT_TRUE(m.mean().isApprox(skill.exploration.mixture.mean(), 1e-2));
  EXPECT_EQ(grid.cells, (std::vector<int>{32, 32}));
}

TEST(NonDetectionPosterior, RefusesASkillThatRotates) {
  const learn::Skill skill = testing::socket_skill();
  EXPECT_THROW(non_detection_posterior(skill, skill.exploration.mixture, {}, sharp(0.9)),
               InputError);
}

TEST(NonDetectionPosterior, RefusesAPathWithoutATimePerWaypointNamingIt) {
  const learn::Skill skill = testing::planar_skill();
  TravelledPath good, bad;
  good.t = Eigen::VectorXd::LinSpaced(3, 0, 1);
  good.pose = Eigen::MatrixXd::Zero(3, 2);
  bad.t = Eigen::VectorXd::LinSpaced(2, 0, 1);  // two times for three waypoints
  bad.pose = Eigen::MatrixXd::Zero(3, 2);
  try {
    (void)non_detection_posterior(skill, skill.exploration.mixture, {good, bad}, sharp(0.9),
                                  {32, 2, 3.5});
    FAIL() << "a path with fewer times than waypoints was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("travelled[1]"), std::string::npos) << e.what();
  }
}

// The fleet's holes lie at 6.0, 6.1, ..., 18.0 mm on a line; the demonstrations' prior says
// N(0, 1 cm^2). Every trial sweeps [-10, 10] mm once, catching whatever it passes (P = 1), so
// it finds the 41 holes in [6, 10] mm and misses the 80 others. From the found positions alone
// the refined mean is theirs, about 8 mm, wherever the rest are. With each miss's non-detection
// folded in (censored observations, EM) and a vanishing prior it is the censored sample's
// maximum-likelihood Gaussian, computed without seek by
// tests/fixtures/generate/censored_fleet_reference.py: mu 11.114 mm, sigma 2.790 mm (the
// predictive's (n + 1) / n and the quadrature's 0.125 mm points allow 0.05 mm).
TEST(MissEvidence, MissesTakeTheRefinedDistributionToWhereTheHolesAre) {
  const learn::Skill skill = line_skill(0.01);
  TravelledPath sweep;
  sweep.t = Eigen::VectorXd::LinSpaced(401, 0, 4);
  sweep.pose = Eigen::VectorXd::LinSpaced(401, -0.01, 0.01);
  std::vector<double> found;
  std::vector<std::vector<TravelledPath>> missed;
  std::vector<int> found_before;
  for (int i = 0; i <= 120; ++i) {
    if (i <= 40) {  // [6, 10] mm
      found.push_back(0.006 + 1e-4 * i);
    } else {
      missed.push_back({sweep});
      found_before.push_back(static_cast<int>(found.size()));
    }
  }
  const Eigen::MatrixXd positions = Eigen::Map<Eigen::VectorXd>(found.data(), found.size());
  const learn::MissEvidence misses = miss_evidence(skill, skill.exploration.mixture, missed,
                                                   found_before, sharp(1.0), {70, 8, 3.5});
  ASSERT_EQ(misses.misses.size(), 80u);
  auto refined = [&](double strength, const learn::MissEvidence& evidence) {
    return learn::refine_exploration(skill.exploration.mixture, positions, {true}, {strength, -1},
                                     evidence);
  };
  const learn::RefinedExploration found_only = refined(4, {});
  EXPECT_NEAR(found_only.mixture.components[0].mean[0], 0.008 * 41 / 45, 1e-9);

  const learn::RefinedExploration censored = refined(1e-6, misses);
  EXPECT_NEAR(censored.mixture.components[0].mean[0], 0.011114, 5e-5);
  EXPECT_NEAR(std::sqrt(censored.mixture.components[0].covariance(0, 0)), 0.002790, 5e-5);
  EXPECT_DOUBLE_EQ(censored.miss_weight, 80.0);
  EXPECT_EQ(censored.mixture.components[0].weight, 1.0);  // exactly: a skill validates it
  EXPECT_LT(censored.iterations, 200);                    // converged

  // The demonstrations' prior of strength 4 widens it, and a wider belief puts the misses'
  // holes further beyond the sweep: still about the holes' own mean, 12 mm.
  const learn::RefinedExploration with_prior = refined(4, misses);
  const learn::GaussianComponent& c = with_prior.mixture.components[0];
  EXPECT_NEAR(c.mean[0], 0.012, 1e-3);
  EXPECT_GT(std::sqrt(c.covariance(0, 0)), 0.002790);
}

// A miss that was never near the prior's mass says nothing: the refinement is the same.
TEST(MissEvidence, AMissFarFromTheHolesChangesNothingButTheCount) {
  const learn::Skill skill = line_skill(0.01);
  TravelledPath far;
  far.t = Eigen::VectorXd::LinSpaced(11, 0, 1);
  far.pose = Eigen::VectorXd::LinSpaced(11, 0.5, 0.51);  // half a metre away
  const learn::MissEvidence misses =
      miss_evidence(skill, skill.exploration.mixture, {{far}}, {0}, sharp(0.9), {70, 4, 3.5});
  ASSERT_EQ(misses.misses.size(), 1u);
  EXPECT_TRUE(misses.misses[0].below_one.empty());
}

TEST(MissEvidence, RefusesAPathOfTheWrongShapeNamingTheMiss) {
  const learn::Skill skill = testing::planar_skill();
  TravelledPath bad;
  bad.t = Eigen::VectorXd::LinSpaced(3, 0, 1);
  bad.pose = Eigen::MatrixXd::Zero(3, 1);  // one coordinate for an (x, y) skill
  try {
    (void)miss_evidence(skill, skill.exploration.mixture, {{bad}}, {0}, sharp(0.9));
    FAIL() << "a one-coordinate path of a two-coordinate skill was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("misses[0].travelled[0]"), std::string::npos) << e.what();
  }
}

TEST(DetectionModel, BilinearInOffsetAndSpeedZeroFromTheLastOffset) {
  Eigen::MatrixXd p(2, 3);
  p << 1.0, 0.5, 0.0,  // at 2 mm/s
      0.8, 0.2, 0.0;   // at 10 mm/s
  const DetectionModel model({0, 0.00025, 0.0005}, {0.002, 0.01}, p);
  EXPECT_DOUBLE_EQ(model.probability(0, 0.002), 1.0);
  EXPECT_NEAR(model.probability(0.000125, 0.002), 0.75, 1e-12);
  EXPECT_NEAR(model.probability(0, 0.006), 0.9, 1e-12);
  EXPECT_NEAR(model.probability(0, 0.05), 0.8, 1e-12);  // clamped in speed
  EXPECT_EQ(model.probability(0.0005, 0.002), 0.0);
  EXPECT_EQ(model.probability(0.01, 0.002), 0.0);
}

TEST(DetectionModel, ReadsTheCommittedCatchMap) {
  const std::string file = std::string(SEEK_SOURCE_DIR) + "/docs/figures/catch-map.csv";
  const DetectionModel model =
      DetectionModel::from_catch_map(read_text_file(file), file, 10, 300, true);
  // A pass over the axis at 5 mm/s seats in every direction but those at 22.5 degrees to the
  // axes, where the tool runs off its commanded line (services/sim/README.md, the catch map).
  EXPECT_GT(model.probability(0, 0.005), 0.5);
  EXPECT_EQ(model.reach(), 0.002);
  EXPECT_THROW(DetectionModel::from_catch_map("offset_mm,speed\n0,1\n", "bad.csv", 10, 300, true),
               InputError);
  // Every direction's passes pooled: at the axis every pass of every direction seats.
  EXPECT_GT(model.probability(0.0003, 0.005), model.probability(0.0015, 0.005));
}

TEST(DensityPlans, TshixSamplesAGridDensityDeterministically) {
  const learn::Skill skill = testing::planar_skill();
  PlanRequest request;
  request.planner = TshixOptions{.samples = 50};
  request.seed = 7;
  request.density.kind = SearchDensity::Kind::kGrid;
  DensityGrid& g = request.density.grid;
  // All the mass in one 4 mm cell 2 cm east: the plan goes there.
  g.lower = Eigen::Vector2d(0.018, -0.002);
  g.upper = Eigen::Vector2d(0.022, 0.002);
  g.cells = {1, 2};
  g.mass = Eigen::Vector2d(1.0, 0.0);
  const SearchPlan a = make_plan(skill, request);
  const SearchPlan b = make_plan(skill, request);
  EXPECT_EQ(a.pose, b.pose);
  EXPECT_GT(a.pose.col(0).maxCoeff(), 0.015);
  EXPECT_LT(a.pose.col(1).maxCoeff(), 0.0035);
  EXPECT_EQ(a.request.density.kind, SearchDensity::Kind::kGrid);

  request.density.grid.mass = Eigen::Vector2d(0.7, 0.7);
  EXPECT_THROW(make_plan(skill, request), InputError);  // does not sum to 1
  request.density.grid.mass = Eigen::Vector3d(0.5, 0.25, 0.25);
  EXPECT_THROW(make_plan(skill, request), InputError);  // one value per cell
}

// The ergodic planner's target is the density too: its Fourier coefficients are the mixture's,
// so the path spends its time where the density's mass is.
TEST(DensityPlans, ErgodicCoversADensityMixture) {
  const learn::Skill skill = testing::planar_skill();
  PlanRequest request;
  ErgodicOptions ergodic;
  ergodic.algorithm = ErgodicAlgorithm::kSmc;
  request.planner = ergodic;
  request.seed = 1;
  const SearchPlan prior_plan = make_plan(skill, request);
  request.density.kind = SearchDensity::Kind::kMixture;
  request.density.mixture.components.push_back(
      {1.0, Eigen::Vector2d(-0.02, 0.01), Eigen::Matrix2d::Identity() * 4e-6});
  const SearchPlan plan = make_plan(skill, request);
  const Eigen::Vector2d mean = plan.pose.colwise().mean().transpose();
  EXPECT_LT(mean.x(), prior_plan.pose.col(0).mean() - 0.01);
  EXPECT_GT(mean.y(), prior_plan.pose.col(1).mean() + 0.005);
  // Scored against what it searched, it is better than the skill's own plan is against it.
  EXPECT_LT(plan.statistics.ergodic_metric,
            ergodic_metric(request.density.mixture, prior_plan.t, prior_plan.pose));
}

}  // namespace
}  // namespace seek::plan
