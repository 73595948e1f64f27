#pragma once
// Reproducible sampling from a skill's exploration distribution.

#include <Eigen/Core>

#include "services/base/random.h"
#include "services/planner/learn/gaussian.h"
#include "services/planner/plan/search_plan.h"

namespace seek::plan {

// The normalised square of a Gaussian mixture, rho^2 / int rho^2: for one Gaussian N(mu, S/2);
// for a mixture the K^2 pairwise products
//   N_k N_l = c_kl N(mu_kl, S_kl),  S_kl = (S_k^-1 + S_l^-1)^-1,
//   mu_kl = S_kl (S_k^-1 mu_k + S_l^-1 mu_l),  c_kl = N(mu_k | mu_l, S_k + S_l),
// weighted by pi_k pi_l c_kl. Degenerate coordinates stay degenerate.
learn::GaussianMixture squared_mixture(const learn::GaussianMixture& mixture);

// `count` points (one per row) drawn from `mixture` with seek::Random: the component by one
// uniform, the point by mean + root * z with z from the ziggurat. A coordinate with zero variance
// is exactly its mean in every sample.
Eigen::MatrixXd sample_mixture(const learn::GaussianMixture& mixture, int count, Random& random);

// The distribution TSHIX samples for `target`.
learn::GaussianMixture sampling_distribution(const learn::GaussianMixture& exploration,
                                             SamplingTarget target);

}  // namespace seek::plan
