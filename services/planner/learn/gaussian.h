#pragma once
// Gaussians and Gaussian mixtures: densities, conditionals and regression.
//
// A covariance may be singular: a coordinate the demonstrator never moved has zero variance,
// and few or collinear samples give a rank-deficient matrix. Such a Gaussian is treated as a
// density on the affine subspace where it lives: its pseudo-inverse and pseudo-determinant
// are computed on the correlation scale (so units do not matter) with a relative eigenvalue
// cutoff, and directions outside the subspace are ignored when evaluating it.

#include <Eigen/Core>
#include <vector>

namespace seek::learn {

struct GaussianComponent {
  double weight = 1.0;
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;
};

struct GaussianMixture {
  std::vector<GaussianComponent> components;

  Eigen::Index dimension() const { return components.empty() ? 0 : components[0].mean.size(); }
  // Moments of the whole mixture.
  Eigen::VectorXd mean() const;
  Eigen::MatrixXd covariance() const;
  // The marginal over coordinates [first, first + count).
  GaussianMixture marginal(Eigen::Index first, Eigen::Index count) const;
};

// Eigenvalues of a correlation matrix below this fraction of the largest are treated as zero.
inline constexpr double kRelativeEigenvalueCutoff = 1e-10;

// A Gaussian prepared for repeated evaluation, N(x | mean, covariance) on its support.
class PreparedGaussian {
 public:
  PreparedGaussian(const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance);

  // log N(x); for a singular covariance the density on its support subspace.
  double log_density(const Eigen::VectorXd& x) const;
  // (x - mean)^T Sigma^+ (x - mean)
  double mahalanobis_squared(const Eigen::VectorXd& x) const;

  Eigen::Index rank() const { return rank_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  // Sigma^+ (the inverse when Sigma is regular).
  const Eigen::MatrixXd& pseudo_inverse() const { return pseudo_inverse_; }
  // A square root: Sigma = root * root^T exactly on the support (zero elsewhere).
  const Eigen::MatrixXd& root() const { return root_; }

 private:
  Eigen::VectorXd mean_;
  Eigen::MatrixXd pseudo_inverse_;
  Eigen::MatrixXd root_;
  Eigen::Index rank_ = 0;
  double log_normaliser_ = 0;  // -0.5 (r log 2 pi + log pdet Sigma)
};

// A mixture prepared for evaluation: densities by log-sum-exp, never underflowing.
class MixtureDensity {
 public:
  explicit MixtureDensity(const GaussianMixture& mixture);

  double log_density(const Eigen::VectorXd& x) const;
  // Posterior component probabilities h_k(x) (sum to 1).
  Eigen::VectorXd responsibilities(const Eigen::VectorXd& x) const;

 private:
  std::vector<PreparedGaussian> components_;
  Eigen::VectorXd log_weights_;
};

// Conditional of a joint Gaussian over (input, output), input first (paper eqs. 5-6):
//   mean(u)    = mu_o + S_oi S_ii^+ (u - mu_i)
//   covariance = S_oo - S_oi S_ii^+ S_io
class GaussianConditional {
 public:
  GaussianConditional(const GaussianComponent& joint, Eigen::Index input_dimension);

  Eigen::VectorXd mean(const Eigen::VectorXd& input) const;
  const Eigen::MatrixXd& covariance() const { return covariance_; }
  const Eigen::MatrixXd& gain() const { return gain_; }  // S_oi S_ii^+

 private:
  Eigen::VectorXd input_mean_;
  Eigen::VectorXd output_mean_;
  Eigen::MatrixXd gain_;
  Eigen::MatrixXd covariance_;
};

// Gaussian mixture regression (Calinon; as in gmr and pbdlib): the conditional of a joint
// mixture over (input, output), input first.
//   h_k(u) ∝ pi_k N(u | mu_k,i, S_k,ii),   mean(u) = sum_k h_k(u) mean_k(u),
//   covariance(u) = sum_k h_k (S*_k + mean_k mean_k^T) - mean mean^T.
// With one component this is exactly GaussianConditional.
class GaussianMixtureRegression {
 public:
  GaussianMixtureRegression(const GaussianMixture& joint, Eigen::Index input_dimension);

  Eigen::Index input_dimension() const { return input_dimension_; }
  Eigen::Index output_dimension() const { return output_dimension_; }
  Eigen::VectorXd mean(const Eigen::VectorXd& input) const;
  Eigen::MatrixXd covariance(const Eigen::VectorXd& input) const;

 private:
  Eigen::Index input_dimension_;
  Eigen::Index output_dimension_;
  MixtureDensity input_density_;
  std::vector<GaussianConditional> conditionals_;
};

}  // namespace seek::learn
