#include "services/planner/learn/gaussian.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "services/base/error.h"

namespace seek::learn {

Eigen::VectorXd GaussianMixture::mean() const {
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(dimension());
  for (const GaussianComponent& c : components) mean += c.weight * c.mean;
  return mean;
}

Eigen::MatrixXd GaussianMixture::covariance() const {
  // Law of total covariance: E[S_k] + Cov[mu_k].
  const Eigen::VectorXd mu = mean();
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(dimension(), dimension());
  for (const GaussianComponent& c : components) {
    const Eigen::VectorXd offset = c.mean - mu;
    covariance += c.weight * (c.covariance + offset * offset.transpose());
  }
  return covariance;
}

GaussianMixture GaussianMixture::marginal(Eigen::Index first, Eigen::Index count) const {
  SEEK_CHECK(first >= 0 && count >= 0 && first + count <= dimension());
  GaussianMixture out;
  for (const GaussianComponent& c : components) {
    out.components.push_back(
        {c.weight, c.mean.segment(first, count), c.covariance.block(first, first, count, count)});
  }
  return out;
}

PreparedGaussian::PreparedGaussian(const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance)
    : mean_(mean) {
  const Eigen::Index d = mean.size();
  SEEK_CHECK(covariance.rows() == d && covariance.cols() == d);
  pseudo_inverse_ = Eigen::MatrixXd::Zero(d, d);
  root_ = Eigen::MatrixXd::Zero(d, 0);

  // Coordinates with positive variance, and their standard deviations.
  std::vector<Eigen::Index> active;
  for (Eigen::Index i = 0; i < d; ++i) {
    if (covariance(i, i) > 0) active.push_back(i);
  }
  const auto n = static_cast<Eigen::Index>(active.size());
  if (n == 0) {
    rank_ = 0;
    log_normaliser_ = 0;  // a point mass: density 1 on its (zero-dimensional) support
    return;
  }
  Eigen::VectorXd scale(n);
  Eigen::MatrixXd correlation(n, n);
  for (Eigen::Index a = 0; a < n; ++a) scale[a] = std::sqrt(covariance(active[a], active[a]));
  for (Eigen::Index a = 0; a < n; ++a) {
    for (Eigen::Index b = 0; b < n; ++b) {
      correlation(a, b) = 0.5 *
                          (covariance(active[a], active[b]) + covariance(active[b], active[a])) /
                          (scale[a] * scale[b]);
    }
  }

  // Rank and pseudo-inverse on the correlation scale.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(correlation);
  SEEK_CHECK(eigen.info() == Eigen::Success);
  const Eigen::VectorXd& lambda = eigen.eigenvalues();  // ascending
  const double cutoff = kRelativeEigenvalueCutoff * std::max(lambda[n - 1], 0.0);
  Eigen::Index kept = 0;
  for (Eigen::Index j = 0; j < n; ++j) kept += lambda[j] > cutoff ? 1 : 0;
  rank_ = kept;
  const Eigen::MatrixXd vectors = eigen.eigenvectors().rightCols(kept);
  const Eigen::VectorXd values = lambda.tail(kept);

  // root_active: n x r with Sigma_active = root root^T. Cholesky when regular.
  Eigen::MatrixXd root_active;
  if (kept == n) {
    const Eigen::LLT<Eigen::MatrixXd> llt(correlation);
    SEEK_CHECK(llt.info() == Eigen::Success);
    root_active = scale.asDiagonal() * Eigen::MatrixXd(llt.matrixL());
  } else {
    root_active = scale.asDiagonal() * vectors * values.cwiseSqrt().asDiagonal();
  }
  const Eigen::MatrixXd inverse_active = scale.cwiseInverse().asDiagonal() * vectors *
                                         values.cwiseInverse().asDiagonal() * vectors.transpose() *
                                         scale.cwiseInverse().asDiagonal();

  root_ = Eigen::MatrixXd::Zero(d, kept);
  for (Eigen::Index a = 0; a < n; ++a) {
    root_.row(active[a]) = root_active.row(a);
    for (Eigen::Index b = 0; b < n; ++b)
      pseudo_inverse_(active[a], active[b]) = inverse_active(a, b);
  }

  // log pdet(Sigma) = log det(root^T root): the product of the non-zero eigenvalues.
  const Eigen::MatrixXd gram = root_active.transpose() * root_active;
  const Eigen::LLT<Eigen::MatrixXd> gram_llt(gram);
  SEEK_CHECK(gram_llt.info() == Eigen::Success);
  const double log_pdet = 2 * gram_llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  log_normaliser_ = -0.5 * (static_cast<double>(kept) * std::log(2 * std::numbers::pi) + log_pdet);
}

double PreparedGaussian::mahalanobis_squared(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd offset = x - mean_;
  return offset.dot(pseudo_inverse_ * offset);
}

double PreparedGaussian::log_density(const Eigen::VectorXd& x) const {
  return log_normaliser_ - 0.5 * mahalanobis_squared(x);
}

MixtureDensity::MixtureDensity(const GaussianMixture& mixture) {
  SEEK_CHECK(!mixture.components.empty());
  log_weights_.resize(static_cast<Eigen::Index>(mixture.components.size()));
  for (size_t k = 0; k < mixture.components.size(); ++k) {
    const GaussianComponent& c = mixture.components[k];
    components_.emplace_back(c.mean, c.covariance);
    log_weights_[static_cast<Eigen::Index>(k)] = std::log(c.weight);
  }
}

namespace {

// log sum exp, stable for any magnitudes.
double log_sum_exp(const Eigen::VectorXd& terms) {
  const double top = terms.maxCoeff();
  if (!std::isfinite(top)) return top;
  return top + std::log((terms.array() - top).exp().sum());
}

}  // namespace

double MixtureDensity::log_density(const Eigen::VectorXd& x) const {
  Eigen::VectorXd terms(log_weights_.size());
  for (Eigen::Index k = 0; k < terms.size(); ++k) {
    terms[k] = log_weights_[k] + components_[static_cast<size_t>(k)].log_density(x);
  }
  return log_sum_exp(terms);
}

Eigen::VectorXd MixtureDensity::responsibilities(const Eigen::VectorXd& x) const {
  Eigen::VectorXd terms(log_weights_.size());
  for (Eigen::Index k = 0; k < terms.size(); ++k) {
    terms[k] = log_weights_[k] + components_[static_cast<size_t>(k)].log_density(x);
  }
  const double total = log_sum_exp(terms);
  if (!std::isfinite(total)) {
    // No component gives x any density (all weights zero): fall back to the weights.
    return log_weights_.array().exp();
  }
  return (terms.array() - total).exp();
}

GaussianConditional::GaussianConditional(const GaussianComponent& joint,
                                         Eigen::Index input_dimension) {
  const Eigen::Index d = joint.mean.size();
  const Eigen::Index m = d - input_dimension;
  SEEK_CHECK(input_dimension >= 0 && m >= 0);
  input_mean_ = joint.mean.head(input_dimension);
  output_mean_ = joint.mean.tail(m);
  const Eigen::MatrixXd s_ii = joint.covariance.topLeftCorner(input_dimension, input_dimension);
  const Eigen::MatrixXd s_oi = joint.covariance.bottomLeftCorner(m, input_dimension);
  const Eigen::MatrixXd s_oo = joint.covariance.bottomRightCorner(m, m);
  const PreparedGaussian input(input_mean_, s_ii);
  gain_ = s_oi * input.pseudo_inverse();
  covariance_ = s_oo - gain_ * s_oi.transpose();
  covariance_ = 0.5 * (covariance_ + covariance_.transpose()).eval();
}

Eigen::VectorXd GaussianConditional::mean(const Eigen::VectorXd& input) const {
  return output_mean_ + gain_ * (input - input_mean_);
}

GaussianMixtureRegression::GaussianMixtureRegression(const GaussianMixture& joint,
                                                     Eigen::Index input_dimension)
    : input_dimension_(input_dimension),
      output_dimension_(joint.dimension() - input_dimension),
      input_density_(joint.marginal(0, input_dimension)) {
  for (const GaussianComponent& c : joint.components) {
    conditionals_.emplace_back(c, input_dimension);
  }
}

Eigen::VectorXd GaussianMixtureRegression::mean(const Eigen::VectorXd& input) const {
  if (conditionals_.size() == 1) return conditionals_[0].mean(input);
  const Eigen::VectorXd h = input_density_.responsibilities(input);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(output_dimension_);
  for (size_t k = 0; k < conditionals_.size(); ++k) {
    mean += h[static_cast<Eigen::Index>(k)] * conditionals_[k].mean(input);
  }
  return mean;
}

Eigen::MatrixXd GaussianMixtureRegression::covariance(const Eigen::VectorXd& input) const {
  if (conditionals_.size() == 1) return conditionals_[0].covariance();
  const Eigen::VectorXd h = input_density_.responsibilities(input);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(output_dimension_);
  Eigen::MatrixXd second = Eigen::MatrixXd::Zero(output_dimension_, output_dimension_);
  for (size_t k = 0; k < conditionals_.size(); ++k) {
    const Eigen::VectorXd mean_k = conditionals_[k].mean(input);
    const double weight = h[static_cast<Eigen::Index>(k)];
    mean += weight * mean_k;
    second += weight * (conditionals_[k].covariance() + mean_k * mean_k.transpose());
  }
  return second - mean * mean.transpose();
}

}  // namespace seek::learn
