#pragma once
// The ergodic metric (Mathew & Mezic 2011): how well the time a trajectory spends in each region
// matches a distribution, by their Fourier coefficients on a box around the distribution.
//
//   E = sum_k Lambda_k (c_k - phi_k)^2,  Lambda_k = (1 + |k|^2)^(-(d+1)/2),
//   F_k(u) = prod_i cos(k_i pi u_i) / h_k,  h_k = ||prod_i cos(k_i pi u_i)||_2 on [0,1]^d,
//   c_k = (1/T) int F_k(u(t)) dt,  phi_k = E_rho[F_k(u)].
//
// Coordinates are normalised to the box, u_i = (x_i - lower_i) / width_i in [0, 1], so the
// metric has no units and a rotation weighs like a translation. The box spans mean +- margin
// standard deviations of the distribution per coordinate (4 by default: the Gaussian mass
// outside is 6e-5 per coordinate), widened to contain the start; trajectory points outside it
// are clamped to its boundary, where the distribution has almost no mass. Coordinates without
// variance (degenerate) are not part of the basis. phi_k is computed in closed form for Gaussian
// mixtures: a product of cosines is a sum of 2^(d-1) cosines of signed frequency combinations,
// and E[cos(w.u + b)] = cos(w.mu + b) exp(-w^T S w / 2). No grid.

#include <Eigen/Core>
#include <vector>

#include "services/planner/learn/gaussian.h"

namespace seek::plan {

// How many coordinates of a mixture have variance (the dimension of its ergodic basis).
int moving_dimension(const learn::GaussianMixture& distribution);

// Coefficients per dimension by default: 10 in 2-D (100 terms), 8 in 3-D (512), fewer above.
int default_coefficients_per_dimension(int dimension);

class ErgodicBasis {
 public:
  // distribution: over all motion coordinates; degenerate ones (zero variance) are skipped.
  // must_contain: points (full coordinates, one per row) the box must include, e.g. the start.
  ErgodicBasis(const learn::GaussianMixture& distribution, int coefficients_per_dimension,
               double margin_std = 4.0, const Eigen::MatrixXd& must_contain = {});

  int dimension() const { return static_cast<int>(coordinates_.size()); }
  int per_dimension() const { return per_dimension_; }
  Eigen::Index count() const { return weights_.size(); }
  const std::vector<Eigen::Index>& coordinates() const { return coordinates_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& width() const { return width_; }
  const Eigen::VectorXd& weights() const { return weights_; }  // Lambda_k
  // Frequency multi-index of coefficient `index`: k_i = frequency(index, i).
  int frequency(Eigen::Index index, int i) const;

  // A point (full coordinates) in box coordinates u, clamped to [0, 1].
  Eigen::VectorXd normalise(const Eigen::VectorXd& x) const;
  // F_k(u) for every k, at box coordinates u.
  void evaluate(const Eigen::VectorXd& u, Eigen::VectorXd& values) const;
  // F_k(u) and dF_k/du_i (count x d), at box coordinates u.
  void evaluate_with_gradient(const Eigen::VectorXd& u, Eigen::VectorXd& values,
                              Eigen::MatrixXd& gradient) const;
  // sum_k weights_k grad_u F_k(u), by sequential tensor contraction: O(d K^d), no count x d matrix.
  Eigen::VectorXd weighted_gradient(const Eigen::VectorXd& weights, const Eigen::VectorXd& u) const;

  // phi_k of a Gaussian mixture over the full coordinates, in closed form.
  Eigen::VectorXd distribution_coefficients(const learn::GaussianMixture& distribution) const;
  // c_k of samples (full coordinates, one per row) with the given time weights (empty: equal).
  Eigen::VectorXd trajectory_coefficients(const Eigen::MatrixXd& points,
                                          const Eigen::VectorXd& time_weights = {}) const;
  double metric(const Eigen::VectorXd& trajectory, const Eigen::VectorXd& distribution) const;

 private:
  void cosines(const Eigen::VectorXd& u, Eigen::MatrixXd& cos_table,
               Eigen::MatrixXd* sin_table) const;

  int per_dimension_;
  std::vector<Eigen::Index> coordinates_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd width_;
  Eigen::VectorXd weights_;
  Eigen::VectorXd inverse_norm_;  // 1 / h_k
};

// Time weights of samples at times t (trapezoidal: each sample holds half of its two intervals).
Eigen::VectorXd trapezoid_time_weights(const Eigen::VectorXd& t);

// The ergodic metric of a timed trajectory against a distribution, with the default basis
// (the box contains the trajectory's first point). Long trajectories are evaluated on at most
// `max_samples` time-uniform samples: the basis resolves nothing finer.
double ergodic_metric(const learn::GaussianMixture& distribution, const Eigen::VectorXd& t,
                      const Eigen::MatrixXd& points, int coefficients_per_dimension = 0,
                      Eigen::Index max_samples = 2048);

}  // namespace seek::plan
