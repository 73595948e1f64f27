#include "services/planner/plan/sampling.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>

namespace seek::plan {
namespace {

learn::GaussianMixture gaussian(const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance) {
  return learn::GaussianMixture{{{1.0, mean, covariance}}};
}

Eigen::Matrix2d correlated() {
  Eigen::Matrix2d s;
  s << 1e-4, 3e-5, 3e-5, 4e-5;
  return s;
}

TEST(Sampling, MomentsMatchTheDistribution) {
  Random random(1);
  const Eigen::Vector2d mean(0.004, -0.002);
  const Eigen::MatrixXd x = sample_mixture(gaussian(mean, correlated()), 200000, random);
  const Eigen::VectorXd m = x.colwise().mean();
  const Eigen::MatrixXd centred = x.rowwise() - m.transpose();
  const Eigen::MatrixXd s = centred.transpose() * centred / static_cast<double>(x.rows());
  EXPECT_NEAR(m[0], mean[0], 5 * std::sqrt(1e-4 / 2e5));
  EXPECT_NEAR(m[1], mean[1], 5 * std::sqrt(4e-5 / 2e5));
  EXPECT_NEAR(s(0, 0), 1e-4, 1e-4 * 0.02);
  EXPECT_NEAR(s(0, 1), 3e-5, 1e-4 * 0.02);
  EXPECT_NEAR(s(1, 1), 4e-5, 4e-5 * 0.02);
}

TEST(Sampling, MixtureWeightsAreRespected) {
  learn::GaussianMixture m;
  m.components.push_back({0.25, Eigen::Vector2d(0, 0), Eigen::Matrix2d::Identity() * 1e-6});
  m.components.push_back({0.75, Eigen::Vector2d(1, 0), Eigen::Matrix2d::Identity() * 1e-6});
  Random random(2);
  const Eigen::MatrixXd x = sample_mixture(m, 40000, random);
  const double right = (x.col(0).array() > 0.5).cast<double>().mean();
  EXPECT_NEAR(right, 0.75, 0.01);
}

TEST(Sampling, DegenerateAxesStayExactlyZero) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  s(0, 0) = 1e-4;
  s(2, 2) = 2e-4;
  s(0, 2) = s(2, 0) = 5e-5;
  Random random(3);
  const Eigen::MatrixXd x = sample_mixture(gaussian(Eigen::Vector3d(0.001, 0, 0), s), 5000, random);
  EXPECT_TRUE((x.col(1).array() == 0.0).all());
  EXPECT_GT(x.col(0).cwiseAbs().maxCoeff(), 0);
  // Coverage-matched sampling too.
  const Eigen::MatrixXd y =
      sample_mixture(squared_mixture(gaussian(Eigen::Vector3d::Zero(), s)), 5000, random);
  EXPECT_TRUE((y.col(1).array() == 0.0).all());
}

TEST(Sampling, ReproducesBitForBitForASeed) {
  Random random(42);
  const Eigen::MatrixXd x =
      sample_mixture(gaussian(Eigen::Vector2d(0.01, 0.02), correlated()), 3, random);
  // Pinned: a change here changes every TSHIX plan.
  const std::uint64_t expected[3][2] = {
      {0x3f8e15644cd605f6ull, 0x3f97ed9b2435f739ull},  // 0.0146892391155715, 0.023367332539684347
      {0x3f992f5f63a15a3aull, 0x3f91124ea1cf6cf8ull},  // 0.02459477468104352, 0.016671398759950912
      {0x3f997c8b0a5a9200ull,
       0x3f91d23ebe064d48ull}};  // 0.024889156825013359, 0.017403583858663724
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 2; ++c)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(x(r, c)), expected[r][c]) << r << "," << c;
  }
}

TEST(Sampling, SquareOfAGaussianHalvesItsCovariance) {
  const learn::GaussianMixture squared =
      squared_mixture(gaussian(Eigen::Vector2d(1, 2), correlated()));
  ASSERT_EQ(squared.components.size(), 1u);
  EXPECT_EQ(squared.components[0].mean, Eigen::Vector2d(1, 2));
  EXPECT_EQ(squared.components[0].covariance, 0.5 * correlated());
}

TEST(Sampling, SquareOfAMixtureIsTheNormalisedSquaredDensity) {
  // 1-D: compare the density of the product mixture with rho^2 / int rho^2 on a fine grid.
  learn::GaussianMixture m;
  m.components.push_back(
      {0.4, Eigen::VectorXd::Constant(1, -1.0), Eigen::MatrixXd::Constant(1, 1, 0.3)});
  m.components.push_back(
      {0.6, Eigen::VectorXd::Constant(1, 1.5), Eigen::MatrixXd::Constant(1, 1, 0.8)});
  const learn::MixtureDensity rho(m);
  const learn::MixtureDensity squared(squared_mixture(m));
  const double h = 1e-3;
  double normaliser = 0;
  for (double x = -10; x <= 10; x += h)
    normaliser += std::exp(2 * rho.log_density(Eigen::VectorXd::Constant(1, x))) * h;
  for (double x : {-2.0, -1.0, 0.0, 0.7, 1.5, 3.0}) {
    const Eigen::VectorXd at = Eigen::VectorXd::Constant(1, x);
    EXPECT_NEAR(std::exp(squared.log_density(at)), std::exp(2 * rho.log_density(at)) / normaliser,
                1e-6)
        << x;
  }
}

}  // namespace
}  // namespace seek::plan
