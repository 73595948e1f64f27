#include "services/planner/learn/mixture_fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "services/base/error.h"
#include "services/base/random.h"
#include "tests/support/matrix_fixture.h"

namespace seek::learn {
namespace {

// n samples of N(mean, covariance) from a seeded stream.
Eigen::MatrixXd sample_gaussian(Random& random, Eigen::Index n, const Eigen::VectorXd& mean,
                                const Eigen::MatrixXd& covariance) {
  const Eigen::MatrixXd root = Eigen::LLT<Eigen::MatrixXd>(covariance).matrixL();
  Eigen::MatrixXd out(n, mean.size());
  Eigen::VectorXd z(mean.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < z.size(); ++j) z[j] = random.normal();
    out.row(i) = (mean + root * z).transpose();
  }
  return out;
}

Eigen::MatrixXd separated_mixture(Random& random) {
  Eigen::MatrixXd a =
      sample_gaussian(random, 3000, Eigen::Vector2d(0, 0), Eigen::Matrix2d::Identity() * 0.01);
  Eigen::MatrixXd b =
      sample_gaussian(random, 2000, Eigen::Vector2d(1, 0), Eigen::Matrix2d::Identity() * 0.02);
  Eigen::Matrix2d s;
  s << 0.02, 0.01, 0.01, 0.02;
  Eigen::MatrixXd c = sample_gaussian(random, 1000, Eigen::Vector2d(0.5, 1), s);
  Eigen::MatrixXd data(6000, 2);
  data << a, b, c;
  return data;
}

// The index of the component whose mean is nearest to `mean`.
size_t nearest_component(const GaussianMixture& m, const Eigen::VectorXd& mean) {
  size_t best = 0;
  for (size_t k = 1; k < m.components.size(); ++k) {
    if ((m.components[k].mean - mean).norm() < (m.components[best].mean - mean).norm()) best = k;
  }
  return best;
}

TEST(MixtureFit, SingleGaussianIsTheExactMaximumLikelihoodEstimate) {
  Random random(11);
  Eigen::Matrix3d s;
  s << 4e-4, 1e-4, 0, 1e-4, 2e-4, -5e-5, 0, -5e-5, 1e-4;
  const Eigen::MatrixXd data = sample_gaussian(random, 500, Eigen::Vector3d(0.4, 0.05, -0.1), s);
  const MixtureFit fit = fit_gaussian(data);
  const Eigen::VectorXd mean = data.colwise().mean();
  const Eigen::MatrixXd centred = data.rowwise() - mean.transpose();
  const Eigen::MatrixXd covariance = centred.transpose() * centred / 500.0;
  ASSERT_EQ(fit.mixture.components.size(), 1u);
  EXPECT_LT((fit.mixture.components[0].mean - mean).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((fit.mixture.components[0].covariance - covariance).cwiseAbs().maxCoeff(), 1e-18);
  // Its mean log-likelihood is the average log density of the samples.
  const PreparedGaussian g(fit.mixture.components[0].mean, fit.mixture.components[0].covariance);
  double sum = 0;
  for (Eigen::Index i = 0; i < data.rows(); ++i) sum += g.log_density(data.row(i).transpose());
  EXPECT_NEAR(fit.mean_log_likelihood, sum / 500.0, 1e-9);
}

TEST(MixtureFit, RecoversKnownParametersFromLargeSamples) {
  for (int d : {2, 6}) {
    Random random(static_cast<std::uint64_t>(d));
    Eigen::MatrixXd a = Eigen::MatrixXd::Identity(d, d);
    for (int i = 1; i < d; ++i) a(i, i - 1) = 0.5;
    const Eigen::MatrixXd s = a * a.transpose() * 0.01;
    const Eigen::VectorXd mean = Eigen::VectorXd::LinSpaced(d, -0.1, 0.1);
    const int n = 200000;
    const MixtureFit fit = fit_gaussian(sample_gaussian(random, n, mean, s));
    const GaussianComponent& c = fit.mixture.components[0];
    for (int i = 0; i < d; ++i) {
      EXPECT_NEAR(c.mean[i], mean[i], 5 * std::sqrt(s(i, i) / n)) << "d=" << d;
      for (int j = 0; j < d; ++j) {
        EXPECT_NEAR(c.covariance(i, j), s(i, j),
                    5 * std::sqrt((s(i, i) * s(j, j) + s(i, j) * s(i, j)) / n));
      }
    }
  }
}

TEST(MixtureFit, EmRecoversAWellSeparatedMixture) {
  Random random(5);
  const MixtureFit fit = fit_gaussian_mixture(separated_mixture(random), 3);
  EXPECT_TRUE(fit.converged);
  const double weights[3] = {0.5, 1.0 / 3, 1.0 / 6};
  const Eigen::Vector2d means[3] = {{0, 0}, {1, 0}, {0.5, 1}};
  for (int k = 0; k < 3; ++k) {
    const GaussianComponent& c = fit.mixture.components[nearest_component(fit.mixture, means[k])];
    EXPECT_NEAR(c.weight, weights[k], 0.01);
    EXPECT_LT((c.mean - means[k]).norm(), 0.01);
  }
  const GaussianComponent& c = fit.mixture.components[nearest_component(fit.mixture, means[2])];
  EXPECT_NEAR(c.covariance(0, 1), 0.01, 0.002);
}

TEST(MixtureFit, BicPicksTheTrueNumberOfComponents) {
  Random random(6);
  const MixtureSelection selection = select_gaussian_mixture(separated_mixture(random), 5);
  EXPECT_EQ(selection.best.mixture.components.size(), 3u);
  ASSERT_EQ(selection.bic.size(), 5u);
  EXPECT_EQ(std::min_element(selection.bic.begin(), selection.bic.end()) - selection.bic.begin(),
            2);
}

TEST(MixtureFit, BicPicksOneForASingleBlob) {
  Random random(8);
  Eigen::Matrix2d s;
  s << 2.5e-4, 4e-5, 4e-5, 2e-4;  // a search area of ~1.5 cm
  const MixtureSelection selection =
      select_gaussian_mixture(sample_gaussian(random, 3000, Eigen::Vector2d(0.005, -0.007), s), 5);
  EXPECT_EQ(selection.best.mixture.components.size(), 1u);
}

TEST(MixtureFit, EffectiveSampleCountScalesTheBicEvidence) {
  const double ll = 1.5;
  EXPECT_DOUBLE_EQ(bic_score(ll, 100, 2, 1), -2 * 100 * ll + 5 * std::log(100.0));
  EXPECT_DOUBLE_EQ(bic_score(ll, 100, 3, 2), -2 * 100 * ll + (2 * 6 + 2 * 3 + 1) * std::log(100.0));
}

TEST(MixtureFit, DegenerateAxisStaysExactlyDegenerate) {
  Random random(9);
  Eigen::MatrixXd data =
      sample_gaussian(random, 400, Eigen::Vector2d(0, 0), Eigen::Matrix2d::Identity() * 1e-4);
  Eigen::MatrixXd with_constant(400, 3);
  with_constant << data.col(0), Eigen::VectorXd::Constant(400, 0.25), data.col(1);
  for (int k : {1, 2}) {
    const MixtureFit fit = fit_gaussian_mixture(with_constant, k);
    EXPECT_EQ(fit.degenerate, (std::vector<Eigen::Index>{1}));
    for (const GaussianComponent& c : fit.mixture.components) {
      EXPECT_EQ(c.mean[1], 0.25);
      EXPECT_TRUE(c.covariance.row(1).isZero(0.0));
      EXPECT_TRUE(c.covariance.col(1).isZero(0.0));
      EXPECT_GT(c.covariance(0, 0), 0);
    }
    EXPECT_TRUE(std::isfinite(fit.mean_log_likelihood));
  }
}

TEST(MixtureFit, NearConstantCoordinateBelowItsThresholdIsDegenerate) {
  Random random(10);
  Eigen::MatrixXd data = sample_gaussian(random, 300, Eigen::Vector2d(0, 0),
                                         Eigen::Vector2d(1e-4, 1e-16).asDiagonal());
  MixtureFitOptions options;
  options.degenerate_std = Eigen::Vector2d(1e-6, 1e-6);
  const MixtureFit fit = fit_gaussian(data, options);
  EXPECT_EQ(fit.degenerate, (std::vector<Eigen::Index>{1}));
}

TEST(MixtureFit, SurvivesDuplicatedAndTooFewSamples) {
  // Two points repeated: each cluster has zero scatter; the floor keeps EM finite.
  Eigen::MatrixXd data(40, 2);
  for (int i = 0; i < 40; ++i)
    data.row(i) = i % 2 ? Eigen::RowVector2d(0, 0) : Eigen::RowVector2d(0.01, 0.02);
  const MixtureFit fit = fit_gaussian_mixture(data, 2);
  EXPECT_TRUE(std::isfinite(fit.mean_log_likelihood));
  for (const GaussianComponent& c : fit.mixture.components) EXPECT_TRUE(c.covariance.allFinite());

  // Fewer samples than dimensions: a rank-deficient but valid ML Gaussian.
  Eigen::MatrixXd few(3, 4);
  few << 1, 2, 3, 4, 2, 1, 0, 3, 0, 0, 1, 1;
  const MixtureFit small = fit_gaussian(few);
  EXPECT_TRUE(std::isfinite(small.mean_log_likelihood));

  try {
    fit_gaussian_mixture(few, 4);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.detail(), ::testing::HasSubstr("needs at least 4 samples; got 3"));
  }
}

TEST(MixtureFit, IsDeterministicForASeed) {
  Random random(12);
  const Eigen::MatrixXd data = separated_mixture(random);
  MixtureFitOptions options;
  options.seed = 77;
  const MixtureFit a = fit_gaussian_mixture(data, 3, options);
  const MixtureFit b = fit_gaussian_mixture(data, 3, options);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(a.mixture.components[k].mean, b.mixture.components[k].mean);
    EXPECT_EQ(a.mixture.components[k].covariance, b.mixture.components[k].covariance);
  }
  EXPECT_EQ(a.mean_log_likelihood, b.mean_log_likelihood);
}

// ---- against scikit-learn 1.2.1 (tests/fixtures/generate/make_gmm_golden.py) ----

GaussianMixture mixture_from_fixture(const Eigen::MatrixXd& weights, const Eigen::MatrixXd& means,
                                     const Eigen::MatrixXd& covariances) {
  GaussianMixture m;
  const Eigen::Index d = means.cols();
  for (Eigen::Index k = 0; k < weights.cols(); ++k) {
    Eigen::MatrixXd covariance(d, d);
    for (Eigen::Index i = 0; i < d * d; ++i) covariance(i / d, i % d) = covariances(k, i);
    m.components.push_back({weights(0, k), means.row(k).transpose(), covariance});
  }
  return m;
}

void expect_mixtures_near(const GaussianMixture& actual, const GaussianMixture& expected,
                          double tolerance) {
  ASSERT_EQ(actual.components.size(), expected.components.size());
  for (size_t k = 0; k < expected.components.size(); ++k) {
    const GaussianComponent& e = expected.components[k];
    const GaussianComponent& a = actual.components[k];
    EXPECT_NEAR(a.weight, e.weight, tolerance) << "component " << k;
    EXPECT_LT((a.mean - e.mean).cwiseAbs().maxCoeff(),
              tolerance * (1 + e.mean.cwiseAbs().maxCoeff()))
        << "component " << k;
    EXPECT_LT((a.covariance - e.covariance).cwiseAbs().maxCoeff(),
              tolerance * e.covariance.cwiseAbs().maxCoeff())
        << "component " << k;
  }
}

class EmStepAgainstScikitLearn : public ::testing::TestWithParam<const char*> {};

TEST_P(EmStepAgainstScikitLearn, OneIterationMatches) {
  auto f = testing::read_matrix_fixture(std::string("gmm/") + GetParam());
  const GaussianMixture start =
      mixture_from_fixture(f["start_weights"], f["start_means"], f["start_covariances"]);
  double start_log_likelihood = 0;
  const GaussianMixture next =
      em_step(f["data"], start, f["regularisation"].row(0).transpose(), &start_log_likelihood);
  EXPECT_NEAR(start_log_likelihood, f["start_mean_log_likelihood"](0, 0), 1e-10);
  expect_mixtures_near(next, mixture_from_fixture(f["weights"], f["means"], f["covariances"]),
                       1e-9);
}

INSTANTIATE_TEST_SUITE_P(Fixtures, EmStepAgainstScikitLearn,
                         ::testing::Values("em_step_2d.txt", "em_step_3d.txt"));

TEST(MixtureFitAgainstScikitLearn, ConvergedFitsAndBicAgree) {
  auto f = testing::read_matrix_fixture("gmm/fit_separated_2d.txt");
  const Eigen::MatrixXd& data = f["data"];
  const Eigen::MatrixXd& reference = f["k_score_bic"];
  MixtureFitOptions options;
  options.absolute_regularisation = Eigen::Vector2d::Constant(1e-6);  // sklearn's reg_covar
  options.restarts = 5;
  int best_k = 0;
  double best_bic = 0;
  for (int k = 1; k <= 4; ++k) {
    const MixtureFit fit = fit_gaussian_mixture(data, k, options);
    // Up to the true K: an equal or better likelihood (EM stops within tol 1e-3 of an optimum).
    // Beyond it, extra components split clusters arbitrarily and the optima differ.
    if (k <= 3) {
      EXPECT_GT(fit.mean_log_likelihood, reference(k - 1, 1) - 2e-3) << "K=" << k;
      EXPECT_LT(fit.bic, reference(k - 1, 2) + 2e-3 * 2 * static_cast<double>(data.rows()))
          << "K=" << k;
    }
    if (k == 1 || fit.bic < best_bic) {
      best_bic = fit.bic;
      best_k = k;
    }
    if (k == 3) {
      const GaussianMixture expected =
          mixture_from_fixture(f["weights_3"], f["means_3"], f["covariances_3"]);
      for (const GaussianComponent& e : expected.components) {
        const GaussianComponent& a = fit.mixture.components[nearest_component(fit.mixture, e.mean)];
        EXPECT_NEAR(a.weight, e.weight, 2e-3);
        EXPECT_LT((a.mean - e.mean).norm(), 2e-3);
        EXPECT_LT((a.covariance - e.covariance).cwiseAbs().maxCoeff(), 1e-3 * 5);
      }
    }
  }
  EXPECT_EQ(best_k, 3);
}

}  // namespace
}  // namespace seek::learn
