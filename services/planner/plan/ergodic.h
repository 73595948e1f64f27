#pragma once
// Ergodic search trajectories (paper Sec. III-B-2): paths whose time average matches the
// exploration distribution, scored by the ergodic metric (ergodic_metric.h), in 2-D and 3-D.
//
// The path is N equal-time steps from the start, x_0 .. x_N, in box coordinates y = u (the
// metric's normalised box). Its cost is
//   J = E(c(y)) + r/N sum |dx_i / l|^2 + w_s/N sum (|dx_i| / l - 1)^2
//       + w_b/N sum_i sum_a [max(0, -y_ia)^2 + max(0, y_ia - 1)^2],
// with dx_i the scaled (metres) step and l = length / N: the metric, a small control effort,
// a speed term that holds every step at l (so the path is as long as asked: the comparison
// with TSHIX is at equal length, as in the paper), and a barrier at the box boundary.
// Three algorithms:
//  - SMC (Mathew & Mezic 2011): the feedback law u = -l B/|B|, B = sum_k Lambda_k S_k(t) grad F_k,
//    S_k(t) the running coefficient error; constant speed; a zero B keeps the last heading.
//  - PTO (Miller & Murphey 2013): gradient descent in the controls of a single (or double)
//    integrator, each direction from the LQ problem of the linearised cost (a Riccati sweep),
//    Armijo backtracking, and projection through the dynamics.
//  - direct: the waypoints themselves optimised by NLopt's L-BFGS with the analytic gradient.
// PTO and direct start from SMC (default) or from a TSHIX itinerary, keep the best iterate, and
// stop on convergence, an iteration budget (never wall-clock) or cancellation.

#include <Eigen/Core>

#include "services/planner/learn/skill.h"
#include "services/planner/plan/cancellation.h"
#include "services/planner/plan/ergodic_metric.h"
#include "services/planner/plan/paths.h"
#include "services/planner/plan/search_plan.h"

namespace seek::plan {

// The most moving coordinates ergodic planning serves: the basis has K^d terms.
inline constexpr int kMaxErgodicDimensions = 4;

struct ErgodicProblemSetup {
  int coefficients = 0;  // per dimension; 0 = default_coefficients_per_dimension
  double length = 0;     // m (scaled), > 0
  int steps = 0;         // 0 = enough for the basis: a step is at most 1/(4K) of the box
  ErgodicWeights weights;
};

// The discretised problem for one skill and start.
class ErgodicProblem {
 public:
  ErgodicProblem(const learn::Skill& skill, const Eigen::VectorXd& start,
                 const ErgodicProblemSetup& setup);

  int steps() const { return steps_; }
  int dimension() const { return basis_.dimension(); }
  double step_bound() const { return step_bound_; }  // l, m (scaled)
  const ErgodicBasis& basis() const { return basis_; }

  // y: (steps + 1) x dimension box coordinates, row 0 the start.
  double metric(const Eigen::MatrixXd& y) const;
  double cost(const Eigen::MatrixXd& y) const;
  // The cost and its parts' gradients: `state` (steps+1 x d) of the metric and the barrier by
  // y_i, `step` (steps x d) of effort and speed bound by the step y_{i+1} - y_i.
  double cost_and_gradients(const Eigen::MatrixXd& y, Eigen::MatrixXd* state,
                            Eigen::MatrixXd* step) const;
  // dJ/dy for rows 1..steps (row 0 is fixed and gets 0).
  double cost_and_gradient(const Eigen::MatrixXd& y, Eigen::MatrixXd* gradient) const;

  Eigen::MatrixXd smc() const;
  // A natural-unit path (first row the start) resampled to steps + 1 points by arc length.
  Eigen::MatrixXd from_path(const Eigen::MatrixXd& path) const;
  // Box coordinates back to a natural-unit path over all motion coordinates.
  Eigen::MatrixXd to_path(const Eigen::MatrixXd& y) const;
  // Scaled metres per box unit, per basis coordinate.
  const Eigen::VectorXd& metres_per_unit() const { return metres_per_unit_; }

 private:
  Eigen::VectorXd start_;   // natural units, all motion coordinates
  Eigen::VectorXd scales_;  // Skill::length_scales
  ErgodicBasis basis_;
  Eigen::VectorXd phi_;
  Eigen::VectorXd metres_per_unit_;
  int steps_;
  double step_bound_;
  ErgodicWeights weights_;
};

struct OptimisationResult {
  Eigen::MatrixXd y;
  double initial_cost = 0;
  double final_cost = 0;
  int iterations = 0;
  bool converged = false;
};

OptimisationResult optimise_pto(const ErgodicProblem& problem, const Eigen::MatrixXd& initial,
                                int iterations, Integrator integrator = Integrator::kSingle,
                                const CancellationCheck& cancelled = {});
OptimisationResult optimise_direct(const ErgodicProblem& problem, const Eigen::MatrixXd& initial,
                                   int iterations, const CancellationCheck& cancelled = {});

// The ergodic search path from `start` for the chosen algorithm and initialisation; the length
// defaults to that of a TSHIX plan of options.match_samples points with this seed.
GeometricPath ergodic_path(const learn::Skill& skill, const ErgodicOptions& options,
                           const Eigen::VectorXd& start, std::uint64_t seed,
                           const CancellationCheck& cancelled = {});

}  // namespace seek::plan
