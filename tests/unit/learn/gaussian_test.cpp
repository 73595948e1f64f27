#include "services/planner/learn/gaussian.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

namespace seek::learn {
namespace {

const double kLog2Pi = std::log(2 * std::numbers::pi);

double log_normal_1d(double x, double mean, double sigma) {
  const double z = (x - mean) / sigma;
  return -0.5 * kLog2Pi - std::log(sigma) - 0.5 * z * z;
}

// Bivariate normal in closed form, with correlation rho.
double log_normal_2d(double x, double y, double mx, double my, double sx, double sy, double rho) {
  const double zx = (x - mx) / sx;
  const double zy = (y - my) / sy;
  return -std::log(2 * std::numbers::pi * sx * sy * std::sqrt(1 - rho * rho)) -
         (zx * zx - 2 * rho * zx * zy + zy * zy) / (2 * (1 - rho * rho));
}

Eigen::Matrix2d covariance_2d(double sx, double sy, double rho) {
  Eigen::Matrix2d s;
  s << sx * sx, rho * sx * sy, rho * sx * sy, sy * sy;
  return s;
}

TEST(Gaussian, DensityIn1D) {
  const PreparedGaussian g(Eigen::VectorXd::Constant(1, 0.2),
                           Eigen::MatrixXd::Constant(1, 1, 0.09));
  for (double x : {-1.0, 0.0, 0.2, 0.5, 3.0}) {
    EXPECT_NEAR(g.log_density(Eigen::VectorXd::Constant(1, x)), log_normal_1d(x, 0.2, 0.3), 1e-12);
  }
}

TEST(Gaussian, DensityIn2DCorrelated) {
  Eigen::Vector2d mean(0.01, -0.02);
  const PreparedGaussian g(mean, covariance_2d(0.015, 0.007, -0.6));
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {0.03, -0.01}, {-0.02, -0.05}}) {
    EXPECT_NEAR(g.log_density(Eigen::Vector2d(x, y)),
                log_normal_2d(x, y, 0.01, -0.02, 0.015, 0.007, -0.6), 1e-10);
  }
}

TEST(Gaussian, DensityIn3DBlock) {
  // (x, y) correlated, z independent: the density factorises.
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  s.topLeftCorner<2, 2>() = covariance_2d(2.0, 0.5, 0.8);
  s(2, 2) = 0.25;
  const PreparedGaussian g(Eigen::Vector3d(1, 2, 3), s);
  const Eigen::Vector3d x(0.5, 2.3, 2.0);
  EXPECT_NEAR(g.log_density(x),
              log_normal_2d(0.5, 2.3, 1, 2, 2.0, 0.5, 0.8) + log_normal_1d(2.0, 3, 0.5), 1e-10);
}

TEST(Gaussian, DensityIn6DInterleavedBlocks) {
  // Three correlated pairs on coordinates (0,3), (1,4), (2,5), with mixed scales (m, N, rad).
  const double sx[3] = {0.01, 5.0, 0.2}, sy[3] = {0.02, 1.0, 0.05}, rho[3] = {0.3, -0.9, 0.5};
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(6, 6);
  Eigen::VectorXd mean(6);
  mean << 0.1, 2.0, -0.3, 0.0, 1.0, 0.2;
  for (int p = 0; p < 3; ++p) {
    const Eigen::Matrix2d block = covariance_2d(sx[p], sy[p], rho[p]);
    s(p, p) = block(0, 0);
    s(p, p + 3) = s(p + 3, p) = block(0, 1);
    s(p + 3, p + 3) = block(1, 1);
  }
  const PreparedGaussian g(mean, s);
  Eigen::VectorXd x(6);
  x << 0.11, -3.0, -0.1, 0.03, 2.5, 0.18;
  double expected = 0;
  for (int p = 0; p < 3; ++p) {
    expected += log_normal_2d(x[p], x[p + 3], mean[p], mean[p + 3], sx[p], sy[p], rho[p]);
  }
  EXPECT_NEAR(g.log_density(x), expected, 1e-9);
  EXPECT_EQ(g.rank(), 6);
  // root root^T reproduces the covariance.
  EXPECT_LT((g.root() * g.root().transpose() - s).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Gaussian, DegenerateAxisIsADensityOnTheSubspace) {
  Eigen::Matrix2d s;
  s << 0.04, 0.0, 0.0, 0.0;  // y never moved
  const PreparedGaussian g(Eigen::Vector2d(0.1, 0.0), s);
  EXPECT_EQ(g.rank(), 1);
  EXPECT_NEAR(g.log_density(Eigen::Vector2d(0.3, 0.0)), log_normal_1d(0.3, 0.1, 0.2), 1e-12);
  EXPECT_TRUE(g.root().row(1).isZero(0.0));  // sampling never moves along y
}

TEST(Gaussian, RankDeficientCovarianceUsesThePseudoInverse) {
  // x = y exactly (collinear samples): a line in 2-D.
  Eigen::Matrix2d s;
  s << 1.0, 1.0, 1.0, 1.0;
  const PreparedGaussian g(Eigen::Vector2d::Zero(), s);
  EXPECT_EQ(g.rank(), 1);
  // Along the line at distance r from the mean: 1-D normal of variance 2 in the line coordinate.
  const double r = 0.7;
  const Eigen::Vector2d on_line(r / std::sqrt(2), r / std::sqrt(2));
  EXPECT_NEAR(g.log_density(on_line), log_normal_1d(r, 0, std::sqrt(2.0)), 1e-9);
  EXPECT_TRUE(std::isfinite(g.log_density(Eigen::Vector2d(1, -1))));
}

TEST(Gaussian, MixtureDensityNeverUnderflows) {
  GaussianMixture mixture;
  mixture.components.push_back({0.3, Eigen::Vector2d(0, 0), Eigen::Matrix2d::Identity() * 1e-6});
  mixture.components.push_back({0.7, Eigen::Vector2d(1, 0), Eigen::Matrix2d::Identity() * 1e-6});
  const MixtureDensity density(mixture);
  const Eigen::Vector2d far(0.0, 1.0);  // 1000 standard deviations from both
  const double log_p = density.log_density(far);
  EXPECT_TRUE(std::isfinite(log_p));
  EXPECT_LT(log_p, -4e5);
  const Eigen::VectorXd h = density.responsibilities(Eigen::Vector2d(0.9, 5.0));
  EXPECT_NEAR(h.sum(), 1.0, 1e-12);
  EXPECT_GT(h[1], 0.999);
}

TEST(Gaussian, MixtureMomentsAndMarginal) {
  GaussianMixture mixture;
  mixture.components.push_back({0.25, Eigen::Vector2d(0, 0), Eigen::Matrix2d::Identity()});
  mixture.components.push_back({0.75, Eigen::Vector2d(4, 0), Eigen::Matrix2d::Identity() * 2});
  EXPECT_TRUE(mixture.mean().isApprox(Eigen::Vector2d(3, 0)));
  // Var x = E[var] + var of means = (0.25 + 1.5) + (0.25 * 9 + 0.75 * 1) = 1.75 + 3
  EXPECT_NEAR(mixture.covariance()(0, 0), 4.75, 1e-12);
  EXPECT_NEAR(mixture.covariance()(1, 1), 1.75, 1e-12);
  EXPECT_EQ(mixture.marginal(1, 1).dimension(), 1);
}

// Joint of (u, o) with o = A u + b + noise(Q): the conditional must return A, b and Q exactly.
GaussianComponent linear_gaussian_joint(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                        const Eigen::MatrixXd& q, const Eigen::VectorXd& mu_u,
                                        const Eigen::MatrixXd& s_uu) {
  const Eigen::Index n = mu_u.size(), m = b.size();
  GaussianComponent joint;
  joint.mean.resize(n + m);
  joint.mean << mu_u, a * mu_u + b;
  joint.covariance.resize(n + m, n + m);
  joint.covariance << s_uu, s_uu * a.transpose(), a * s_uu, a * s_uu * a.transpose() + q;
  return joint;
}

TEST(Gaussian, ConditionalIn2DMatchesTheClosedForm) {
  const double sx = 0.02, sy = 3.0, rho = 0.7, mx = 0.01, my = -1.0;
  GaussianComponent joint{1.0, Eigen::Vector2d(mx, my), covariance_2d(sx, sy, rho)};
  const GaussianConditional conditional(joint, 1);
  const double x = 0.05;
  EXPECT_NEAR(conditional.mean(Eigen::VectorXd::Constant(1, x))[0], my + rho * sy / sx * (x - mx),
              1e-12);
  EXPECT_NEAR(conditional.covariance()(0, 0), sy * sy * (1 - rho * rho), 1e-12);
}

TEST(Gaussian, ConditionalIn6DRecoversTheLinearModel) {
  Eigen::Matrix3d a;
  a << 1, 2, 0, -0.5, 0, 3, 0.1, 0.2, 0.3;
  const Eigen::Vector3d b(1, -2, 0.5);
  Eigen::Matrix3d q;
  q << 0.5, 0.1, 0, 0.1, 0.4, 0.05, 0, 0.05, 0.3;
  Eigen::Matrix3d s_uu;
  s_uu << 2, 0.3, 0.1, 0.3, 1, -0.2, 0.1, -0.2, 0.5;
  const GaussianConditional conditional(
      linear_gaussian_joint(a, b, q, Eigen::Vector3d(0.1, 0.2, 0.3), s_uu), 3);
  EXPECT_LT((conditional.gain() - a).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((conditional.covariance() - q).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector3d u(-1, 0.5, 2);
  EXPECT_LT((conditional.mean(u) - (a * u + b)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Gaussian, ConditionalOnASingularBlockIgnoresTheDegenerateInput) {
  // u2 never moved (zero variance); o = 4 u1 + noise.
  Eigen::MatrixXd a(1, 2);
  a << 4, 0;
  Eigen::Matrix2d s_uu;
  s_uu << 0.01, 0, 0, 0;
  const GaussianConditional conditional(
      linear_gaussian_joint(a, Eigen::VectorXd::Constant(1, 1.0),
                            Eigen::MatrixXd::Constant(1, 1, 0.2), Eigen::Vector2d::Zero(), s_uu),
      2);
  EXPECT_NEAR(conditional.gain()(0, 0), 4.0, 1e-12);
  EXPECT_EQ(conditional.gain()(0, 1), 0.0);
  const Eigen::VectorXd mean = conditional.mean(Eigen::Vector2d(0.1, 1e6));
  EXPECT_NEAR(mean[0], 1.4, 1e-12);
  EXPECT_NEAR(conditional.covariance()(0, 0), 0.2, 1e-12);
}

TEST(Gaussian, RegressionWithOneComponentIsTheConditional) {
  GaussianComponent joint{1.0, Eigen::Vector2d(0, 1), covariance_2d(1, 2, 0.5)};
  GaussianMixture mixture{{joint}};
  const GaussianMixtureRegression regression(mixture, 1);
  const GaussianConditional conditional(joint, 1);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.7);
  EXPECT_EQ(regression.mean(u), conditional.mean(u));
  EXPECT_EQ(regression.covariance(u), conditional.covariance());
}

TEST(Gaussian, RegressionBlendsComponentsByInputResponsibility) {
  // Two regimes: for u near -1 the output is +u, for u near +1 it is -u (slopes +-1 via rho).
  GaussianMixture mixture;
  mixture.components.push_back({0.5, Eigen::Vector2d(-1, -1), covariance_2d(0.1, 0.1, 0.9)});
  mixture.components.push_back({0.5, Eigen::Vector2d(1, -1), covariance_2d(0.1, 0.1, -0.9)});
  const GaussianMixtureRegression regression(mixture, 1);
  // Far into one regime the output follows that component's conditional.
  const Eigen::VectorXd left = Eigen::VectorXd::Constant(1, -1.2);
  EXPECT_NEAR(regression.mean(left)[0], -1 + 0.9 * (-0.2), 1e-9);
  // At u = 0 both have equal responsibility: the mean is the average of the two conditionals.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  EXPECT_NEAR(regression.mean(zero)[0], 0.5 * ((-1 + 0.9) + (-1 + 0.9)), 1e-12);
  // And the covariance includes the spread between them (law of total covariance).
  const double within = 0.01 * (1 - 0.81);
  EXPECT_NEAR(regression.covariance(zero)(0, 0), within, 1e-12);
}

}  // namespace
}  // namespace seek::learn
