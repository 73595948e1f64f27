// The refinement law against closed forms worked by hand (learn/refine.h).
#include "services/planner/learn/refine.h"

#include <gtest/gtest.h>

#include "services/base/error.h"

namespace seek::learn {
namespace {

GaussianMixture one_gaussian(const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance) {
  GaussianMixture m;
  m.components.push_back({1.0, mean, covariance});
  return m;
}

// Prior N(0, 1), strength 2 (kappa0 = 2, nu0 = 2 + 1 + 1 = 4, Psi0 = 2); data {1, 3}:
// n = 2, xbar = 2, C = 2; kappa = 4, nu = 6, mu = (0 + 4) / 4 = 1,
// Psi = 2 + 2 + (2 * 2 / 4) * 4 = 8, predictive variance = 8 * (5 / 4) / (6 - 1 - 1) = 2.5.
TEST(RefineExploration, ConjugateUpdateOnKnownData) {
  const GaussianMixture prior = one_gaussian(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Ones(1, 1));
  Eigen::MatrixXd found(2, 1);
  found << 1, 3;
  const RefinedExploration r = refine_exploration(prior, found, {true}, {2.0, -1.0});
  ASSERT_EQ(r.mixture.components.size(), 1u);
  EXPECT_NEAR(r.mixture.components[0].mean[0], 1.0, 1e-12);
  EXPECT_NEAR(r.mixture.components[0].covariance(0, 0), 2.5, 1e-12);
  EXPECT_NEAR(r.mixture.components[0].weight, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.weight, 2.0);
}

// The same with a half-life of one found position: the older (1) weighs 1/2.
// n = 1.5, xbar = 7/3, C = 1/2 (16/9) + 4/9 = 4/3; kappa = 3.5, nu = 5.5,
// mu = (1.5 * 7/3) / 3.5 = 1, Psi = 2 + 4/3 + (3 / 3.5)(49 / 9) = 8,
// variance = 8 * (4.5 / 3.5) / (5.5 - 2) = 72 / 24.5.
TEST(RefineExploration, ForgettingHalvesTheOlderEvidence) {
  const GaussianMixture prior = one_gaussian(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Ones(1, 1));
  Eigen::MatrixXd found(2, 1);
  found << 1, 3;
  const RefinedExploration r = refine_exploration(prior, found, {true}, {2.0, 1.0});
  EXPECT_NEAR(r.mixture.components[0].mean[0], 1.0, 1e-12);
  EXPECT_NEAR(r.mixture.components[0].covariance(0, 0), 72.0 / 24.5, 1e-12);
  EXPECT_DOUBLE_EQ(r.weight, 1.5);
}

TEST(RefineExploration, NoEvidenceIsThePriorPredictive) {
  Eigen::Matrix2d s;
  s << 4e-4, 1e-4, 1e-4, 2e-4;
  const GaussianMixture prior = one_gaussian(Eigen::Vector2d(0.01, -0.02), s);
  const RefinedExploration r =
      refine_exploration(prior, Eigen::MatrixXd(0, 2), {true, true}, {4.0, 100});
  // kappa = 4, nu = 4 + 3: covariance = 4 S (5/4) / 4 = 1.25 S.
  EXPECT_TRUE(r.mixture.components[0].mean.isApprox(prior.components[0].mean));
  EXPECT_TRUE(r.mixture.components[0].covariance.isApprox(1.25 * s, 1e-12));
}

TEST(RefineExploration, ManyFoundPositionsOutweighThePrior) {
  const GaussianMixture prior =
      one_gaussian(Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity() * 1e-4);
  // A fixture 5 mm off, 1 mm spread: a regular grid of 41 x 41 points with that mean.
  Eigen::MatrixXd found(41 * 41, 2);
  for (int i = 0; i < 41; ++i)
    for (int j = 0; j < 41; ++j)
      found.row(i * 41 + j) << 0.005 + (i - 20) * 1e-4, -0.002 + (j - 20) * 1e-4;
  const RefinedExploration r = refine_exploration(prior, found, {true, true}, {4.0, -1});
  EXPECT_NEAR(r.mixture.components[0].mean[0], 0.005, 2e-5);
  EXPECT_NEAR(r.mixture.components[0].mean[1], -0.002, 1e-5);
  // The law with these numbers: n = 1681, kappa = 1685, nu - d - 1 = 1685, the grid's
  // population variance 1e-8 (41^2 - 1) / 12 per axis, the prior's 1e-4 and the shift's term.
  const double n = 1681, kappa = 1685;
  const double psi_yy = 4 * 1e-4 + n * 1e-8 * (41 * 41 - 1) / 12.0 + 4 * n / kappa * 0.002 * 0.002;
  EXPECT_NEAR(r.mixture.components[0].covariance(1, 1), psi_yy * (kappa + 1) / (kappa * 1685),
              1e-15);
  EXPECT_NEAR(r.mixture.components[0].covariance(1, 1), 1.4e-6, 0.3e-6);  // nearly the data's
}

TEST(RefineExploration, DegenerateCoordinatesStayDegenerate) {
  Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
  s(0, 0) = 1e-4;
  const GaussianMixture prior = one_gaussian(Eigen::Vector2d::Zero(), s);
  Eigen::MatrixXd found(3, 2);
  found << 0.001, 0.3, 0.002, -0.2, 0.003, 0.1;
  const RefinedExploration r = refine_exploration(prior, found, {true, false}, {4.0, -1});
  EXPECT_EQ(r.mixture.components[0].mean[1], 0.0);
  EXPECT_EQ(r.mixture.components[0].covariance.row(1).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(r.mixture.components[0].mean[0], 0.0);
}

TEST(RefineExploration, MixtureComponentsTakeTheirOwnEvidence) {
  GaussianMixture prior;
  prior.components.push_back(
      {0.5, Eigen::VectorXd::Constant(1, -1.0), Eigen::MatrixXd::Ones(1, 1)});
  prior.components.push_back({0.5, Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Ones(1, 1)});
  Eigen::MatrixXd found(20, 1);
  for (int i = 0; i < 20; ++i) found(i, 0) = 1.5 + 0.01 * (i - 10);  // all by the second
  const RefinedExploration r = refine_exploration(prior, found, {true}, {4.0, -1});
  EXPECT_LT(r.mixture.components[0].mean[0], -0.7);  // kept near the demonstrations
  EXPECT_GT(r.mixture.components[1].mean[0], 1.35);
  EXPECT_GT(r.mixture.components[1].weight, 0.85);
  EXPECT_GT(r.iterations, 1);
}

TEST(RefineExploration, RefusesNonFinitePositionsAndAnEmptyPrior) {
  const GaussianMixture prior = one_gaussian(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Ones(1, 1));
  Eigen::MatrixXd found(1, 1);
  found << std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(refine_exploration(prior, found, {true}, {}), InputError);
  EXPECT_THROW(refine_exploration(prior, Eigen::MatrixXd(0, 1), {true}, {0.0, 1}), InputError);
}

TEST(RefineSkill, EveryVersionStartsFromTheDemonstrationsPrior) {
  Skill demo;
  demo.id = "demo";
  demo.motion = {Channel::kX};
  demo.exploration.mixture = one_gaussian(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Ones(1, 1));
  Eigen::MatrixXd found(2, 1);
  found << 1, 3;
  Skill v2 = refine_skill(demo, found, {}, {2.0, -1}, "peg");
  EXPECT_EQ(v2.lineage.family, "peg");
  EXPECT_EQ(v2.lineage.generation, 1u);
  EXPECT_EQ(v2.lineage.parent_id, "demo");
  EXPECT_EQ(v2.lineage.prior_id, "demo");
  EXPECT_EQ(v2.lineage.evidence.found_positions, 2u);
  EXPECT_NEAR(v2.exploration.mixture.components[0].mean[0], 1.0, 1e-12);
  v2.id = "v2";
  // Refining v2 with the same evidence gives v2's distribution again, not a double count.
  const Skill v3 = refine_skill(v2, found, {}, {2.0, -1}, "");
  EXPECT_EQ(v3.lineage.family, "peg");
  EXPECT_EQ(v3.lineage.generation, 2u);
  EXPECT_EQ(v3.lineage.parent_id, "v2");
  EXPECT_EQ(v3.lineage.prior_id, "demo");
  EXPECT_NEAR(v3.exploration.mixture.components[0].covariance(0, 0), 2.5, 1e-12);
}

}  // namespace
}  // namespace seek::learn
