#include "services/planner/plan/ergodic_metric.h"

#include <gtest/gtest.h>

#include <cmath>

#include "services/base/random.h"
#include "services/planner/plan/sampling.h"

namespace seek::plan {
namespace {

learn::GaussianMixture correlated_2d() {
  Eigen::Matrix2d s;
  s << 1e-4, -4e-5, -4e-5, 6e-5;
  return {{{1.0, Eigen::Vector2d(0.003, -0.002), s}}};
}

learn::GaussianMixture mixture_2d() {
  learn::GaussianMixture m;
  Eigen::Matrix2d a, b;
  a << 2e-5, 5e-6, 5e-6, 1e-5;
  b << 1e-5, -3e-6, -3e-6, 3e-5;
  m.components.push_back({0.3, Eigen::Vector2d(-0.01, 0.0), a});
  m.components.push_back({0.7, Eigen::Vector2d(0.008, 0.004), b});
  return m;
}

learn::GaussianMixture correlated_3d() {
  Eigen::Matrix3d s;
  s << 4e-5, 1e-5, 2e-4, 1e-5, 2.5e-5, -1e-4, 2e-4, -1e-4, 0.04;
  return {{{1.0, Eigen::Vector3d(0.002, 0.003, 0.05), s}}};
}

// phi_k by brute-force quadrature of rho * F_k (midpoint rule) over the box widened by `extend`
// box widths on every side; F_k continues beyond the box as its cosines do.
Eigen::VectorXd numerical_coefficients(const ErgodicBasis& basis, const learn::GaussianMixture& rho,
                                       int cells, double extend = 0.25) {
  const learn::MixtureDensity density(rho);
  const int d = basis.dimension();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(basis.count());
  Eigen::VectorXd values;
  long total = 1;
  for (int a = 0; a < d; ++a) total *= cells;
  const double span = 1 + 2 * extend;
  const double cell_volume = basis.width().prod() * std::pow(span, d) / static_cast<double>(total);
  for (long index = 0; index < total; ++index) {
    Eigen::VectorXd u(d), x(d);
    long rest = index;
    for (int a = 0; a < d; ++a) {
      u[a] = -extend + span * (static_cast<double>(rest % cells) + 0.5) / cells;
      rest /= cells;
      x[a] = basis.lower()[a] + u[a] * basis.width()[a];
    }
    basis.evaluate(u, values);
    sum += std::exp(density.log_density(x)) * cell_volume * values;
  }
  return sum;
}

TEST(ErgodicMetric, ClosedFormCoefficientsMatchQuadratureIn2D) {
  for (const learn::GaussianMixture& rho : {correlated_2d(), mixture_2d()}) {
    const ErgodicBasis basis(rho, 10);
    const Eigen::VectorXd closed = basis.distribution_coefficients(rho);
    EXPECT_LT((closed - numerical_coefficients(basis, rho, 600)).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_NEAR(closed[0], 1.0, 1e-12);  // F_0 = 1: the total mass
    // Truncation to the box (4 standard deviations) changes no coefficient by more than 1e-3.
    EXPECT_LT((closed - numerical_coefficients(basis, rho, 400, 0.0)).cwiseAbs().maxCoeff(), 1e-3);
  }
}

TEST(ErgodicMetric, ClosedFormCoefficientsMatchQuadratureIn3D) {
  const learn::GaussianMixture rho = correlated_3d();
  const ErgodicBasis basis(rho, 6);
  EXPECT_LT((basis.distribution_coefficients(rho) - numerical_coefficients(basis, rho, 120))
                .cwiseAbs()
                .maxCoeff(),
            1e-5);
}

TEST(ErgodicMetric, SampleCoefficientsConvergeToTheDistributions) {
  const learn::GaussianMixture rho = mixture_2d();
  const ErgodicBasis basis(rho, 10);
  const Eigen::VectorXd phi = basis.distribution_coefficients(rho);
  Random random(1);
  double previous = 1e9;
  for (int n : {1000, 10000, 100000}) {
    const double e =
        basis.metric(basis.trajectory_coefficients(sample_mixture(rho, n, random)), phi);
    EXPECT_LT(e, previous);
    previous = e;
  }
  EXPECT_LT(previous, 1e-4);
}

TEST(ErgodicMetric, AParkedTrajectoryScoresBadly) {
  const learn::GaussianMixture rho = correlated_2d();
  Random random(2);
  const Eigen::MatrixXd samples = sample_mixture(rho, 20000, random);
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(20000, 0, 199.99);
  // Every sample counts (no time-uniform resampling: these samples jump, they do not move).
  const double good = ergodic_metric(rho, t, samples, 0, 20000);
  const Eigen::MatrixXd parked = Eigen::MatrixXd::Zero(20000, 2);
  const double bad = ergodic_metric(rho, t, parked, 0, 20000);
  EXPECT_LT(good, 1e-3);
  EXPECT_GT(bad, 0.1);
  EXPECT_GT(bad, 100 * good);
}

TEST(ErgodicMetric, GradientMatchesFiniteDifferences) {
  const ErgodicBasis basis(correlated_3d(), 5);
  const Eigen::Vector3d u(0.3, 0.55, 0.71);
  Eigen::VectorXd values, plus, minus;
  Eigen::MatrixXd gradient;
  basis.evaluate_with_gradient(u, values, gradient);
  Eigen::VectorXd check;
  basis.evaluate(u, check);
  EXPECT_LT((values - check).cwiseAbs().maxCoeff(), 1e-12);
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d up = u, down = u;
    up[a] += 1e-6;
    down[a] -= 1e-6;
    basis.evaluate(up, plus);
    basis.evaluate(down, minus);
    EXPECT_LT(((plus - minus) / 2e-6 - gradient.col(a)).cwiseAbs().maxCoeff(), 1e-5);
  }
}

TEST(ErgodicMetric, DegenerateCoordinatesAreNotPartOfTheBasis) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  s(0, 0) = 1e-4;
  s(2, 2) = 2e-4;
  const learn::GaussianMixture rho{{{1.0, Eigen::Vector3d::Zero(), s}}};
  const ErgodicBasis basis(rho, 10);
  EXPECT_EQ(basis.dimension(), 2);
  EXPECT_EQ(basis.count(), 100);
}

TEST(ErgodicMetric, TimeWeightsAreTrapezoidal) {
  const Eigen::VectorXd w = trapezoid_time_weights(Eigen::Vector3d(0, 1, 3));
  EXPECT_EQ(w, Eigen::Vector3d(0.5, 1.5, 1.0));
}

}  // namespace
}  // namespace seek::plan
