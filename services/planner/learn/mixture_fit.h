#pragma once
// Maximum-likelihood Gaussians and Gaussian mixtures (EM), and BIC model selection.
//
// A single Gaussian is the exact ML estimate (sample mean, covariance with divisor n). A mixture
// is fitted by EM from k-means++ initialisations (several restarts, the best likelihood kept),
// with responsibilities by log-sum-exp and a covariance floor relative to each coordinate's
// variance: scikit-learn's absolute 1e-6 would add a 1 mm standard deviation to metre data whose
// spread is a centimetre. A coordinate whose standard deviation is at or below its degeneracy
// threshold is held at its mean with zero variance and left out of EM and of the BIC count.
//
// Deterministic: sums run in a fixed order (no cache-size-dependent matrix products), and all
// randomness comes from seek::Random with the given seed.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "services/planner/learn/gaussian.h"

namespace seek::learn {

struct MixtureFitOptions {
  int max_iterations = 100;
  double tolerance = 1e-3;  // stop when the mean log-likelihood gains less than this
  int restarts = 3;         // k-means++ initialisations; the best final likelihood is kept
  double relative_regularisation = 1e-6;  // added to each variance: this times the data variance
  // If not empty: the value added to each variance, per coordinate (scikit-learn's reg_covar).
  Eigen::VectorXd absolute_regularisation;
  // Per coordinate: a standard deviation at or below this makes it degenerate. Empty: only an
  // exactly constant coordinate is degenerate.
  Eigen::VectorXd degenerate_std;
  std::uint64_t seed = 0;
  // For the BIC only: how many independent samples the data is worth (0: one per row).
  // Demonstrations are time series: consecutive samples are nearly equal, and counting each as
  // independent evidence makes the BIC pick ever more components (the paper's overfitting).
  double effective_samples = 0;
};

struct MixtureFit {
  GaussianMixture mixture;
  double mean_log_likelihood = 0;  // per sample, under `mixture`, over non-degenerate coordinates
  double bic = 0;
  int iterations = 0;  // EM iterations of the kept restart (0 for one Gaussian)
  bool converged = true;
  std::vector<Eigen::Index> degenerate;
};

// The fewest samples per free parameter dimension that a fit accepts: n >= K (d + 1).
// data: one row per sample. Throws InputError when there are too few samples.
MixtureFit fit_gaussian(const Eigen::MatrixXd& data, const MixtureFitOptions& options = {});
MixtureFit fit_gaussian_mixture(const Eigen::MatrixXd& data, int components,
                                const MixtureFitOptions& options = {});

struct MixtureSelection {
  MixtureFit best;
  std::vector<double> bic;  // of K = 1 .. max_components
};

// Fits K = 1 .. max_components and keeps the lowest BIC.
MixtureSelection select_gaussian_mixture(const Eigen::MatrixXd& data, int max_components,
                                         const MixtureFitOptions& options = {});

// BIC = -2 n loglik_mean + p ln n, p = K d(d+1)/2 + K d + K - 1 (full covariances).
double bic_score(double mean_log_likelihood, double samples, Eigen::Index dimension,
                 int components);

// One EM iteration from `start`: E-step under it, then M-step with the per-coordinate values
// `regularisation` added to the covariance diagonals (scikit-learn's convention: nk gets
// 10 eps added). Returns the new mixture; `mean_log_likelihood` receives the E-step's mean
// log-likelihood under `start`. For tests against reference implementations.
GaussianMixture em_step(const Eigen::MatrixXd& data, const GaussianMixture& start,
                        const Eigen::VectorXd& regularisation, double* mean_log_likelihood);

}  // namespace seek::learn
