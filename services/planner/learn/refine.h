#pragma once
// Refining a skill's exploration distribution with the positions at which the fleet found the
// hole (the search frame of each trial: its start is the origin).
//
// The law. The demonstrations' exploration mixture {pi_k, m_k, S_k} is the prior. Component k
// gets a Normal-Inverse-Wishart prior of strength a_k = s pi_k found positions (s is
// RefineSettings::prior_strength):
//   mu, Sigma ~ NIW(m_k, kappa0 = a_k, nu0 = a_k + d + 1, Psi0 = a_k S_k),
// so that E[Sigma] = S_k and E[mu] = m_k, with d the number of moving coordinates. Found
// position x_i (oldest first, n of them) weighs w_i = 2^(-age_i / h), age_i = n - 1 - i the
// number found after it and h the half-life (no forgetting when h <= 0). With responsibilities
// r_ik, n_k = sum w r, xbar_k = sum w r x / n_k, C_k = sum w r (x - xbar_k)(x - xbar_k)^T:
//   kappa = a_k + n_k, nu = nu0 + n_k, mu_k = (a_k m_k + n_k xbar_k) / kappa,
//   Psi = Psi0 + C_k + (a_k n_k / kappa) (xbar_k - m_k)(xbar_k - m_k)^T,
// and the refined component is the posterior predictive's moments (a Student-t matched by a
// Gaussian): mean mu_k, covariance Psi (kappa + 1) / (kappa (nu - d - 1)), with weight
// (a_k + n_k) / (s + sum_i w_i). With one component r_ik = 1 and this is the conjugate update
// exactly. With several it is MAP-EM: the responsibilities come from the refined components and
// are iterated to convergence (a weighted refit that the prior keeps near the demonstrations).
// Degenerate coordinates stay degenerate: plans never move along them, whatever was found.
//
// Misses are data too. A trial that ran its plans out says where the hole was not: its
// likelihood L_j(x) = P(missed | hole at x) is the Bayesian continuation's (plan/continuation.h)
// along the path it travelled. Its hole x_j is then a censored observation, and the update is
// EM: the E-step takes each miss's posterior q(x, k) L_j(x) / Z_j under the refined mixture q
// (on a quadrature shared by all misses), and its weighted expected counts, sums and second
// moments join the found positions' in the law above (the scatter C_k from the second moments,
// so the misses' own spread counts). Iterated to convergence. Without misses, refining from
// successes alone favours holes the current distribution already finds (they are found more
// often); the misses correct that, and the forgetting half-life bounds how long it lasts.

#include <Eigen/Core>
#include <vector>

#include "services/planner/learn/skill.h"

namespace seek::learn {

struct RefineSettings {
  double prior_strength = 4;  // the prior's weight, in found positions (> 0)
  double half_life = 100;     // outcomes used (found and missed); <= 0: nothing forgotten
};

// Trials that searched and did not find the hole: each one's likelihood P(missed | hole at x)
// on a quadrature they share (points in the mixture's coordinates, each with its cell's volume).
struct MissEvidence {
  Eigen::MatrixXd points;  // one per row
  Eigen::VectorXd volume;
  struct Miss {
    // (point, likelihood) where the likelihood is below 1; 1 at every point not listed.
    std::vector<std::pair<Eigen::Index, double>> below_one;
    int found_before = 0;  // found positions older than this miss (for forgetting)
  };
  std::vector<Miss> misses;  // oldest first
};

struct RefinedExploration {
  GaussianMixture mixture;
  double weight = 0;       // sum of the found positions' and misses' weights
  double miss_weight = 0;  // the misses' part of it
  int iterations = 0;
};

// `found`: one found position per row, oldest first, in the mixture's coordinates; `moving`
// marks the coordinates that are not degenerate. Throws InputError on a non-finite position or
// a miss that the quadrature cannot hold (a point out of range, a likelihood outside [0, 1],
// or one whose likelihood leaves no mass under the prior).
RefinedExploration refine_exploration(const GaussianMixture& prior, const Eigen::MatrixXd& found,
                                      const std::vector<bool>& moving,
                                      const RefineSettings& settings,
                                      const MissEvidence& misses = {});

// What every refinement of `current`'s lineage starts from: the demonstrations' distribution.
const GaussianMixture& refinement_prior(const Skill& current);

// The new version of `current`: its exploration refined from its lineage's prior (the
// demonstrations' distribution, so that evidence counts once however many versions came
// before), generation + 1, `current` as parent. `evidence` describes `found`. The id is left
// empty (assigned where the skill is serialised).
Skill refine_skill(const Skill& current, const Eigen::MatrixXd& found, Evidence evidence,
                   const RefineSettings& settings, const std::string& family,
                   const MissEvidence& misses = {});

}  // namespace seek::learn
