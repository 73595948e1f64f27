#include "services/planner/plan/ergodic.h"

#include <cmath>
#include <nlopt.hpp>

#include "services/base/error.h"
#include "services/planner/plan/paths.h"
#include "services/planner/plan/time_parameterisation.h"

namespace seek::plan {
namespace {

constexpr int kMinSteps = 200;
constexpr int kMaxSteps = 2000;

// Armijo backtracking (as ErgodicControl.jl): sufficient decrease 0.5, halving, 50 tries.
constexpr double kArmijoDecrease = 0.5;
constexpr double kArmijoShrink = 0.5;
constexpr int kArmijoTries = 50;

// The descent metric of PTO's LQ problem, per state and control (box units).
constexpr double kDescentStateWeight = 0.1;
constexpr double kDescentControlWeight = 1.0;

}  // namespace

ErgodicProblem::ErgodicProblem(const learn::Skill& skill, const Eigen::VectorXd& start,
                               const ErgodicProblemSetup& setup)
    : start_(start),
      scales_(skill.length_scales()),
      basis_(skill.exploration.mixture,
             setup.coefficients > 0 ? setup.coefficients
                                    : default_coefficients_per_dimension(
                                          std::max(1, moving_dimension(skill.exploration.mixture))),
             4.0, start.transpose()),
      weights_(setup.weights) {
  if (basis_.dimension() == 0) {
    throw InputError("ergodic", "the skill has no coordinate the demonstrator moved");
  }
  if (basis_.dimension() > kMaxErgodicDimensions) {
    throw InputError("ergodic",
                     "ergodic planning serves up to " + std::to_string(kMaxErgodicDimensions) +
                         " moving coordinates (the basis grows as K^d); this skill has " +
                         std::to_string(basis_.dimension()));
  }
  SEEK_CHECK(setup.length > 0);
  phi_ = basis_.distribution_coefficients(skill.exploration.mixture);
  metres_per_unit_.resize(basis_.dimension());
  for (int a = 0; a < basis_.dimension(); ++a) {
    metres_per_unit_[a] = basis_.width()[a] * scales_[basis_.coordinates()[static_cast<size_t>(a)]];
  }
  if (setup.steps > 0) {
    steps_ = setup.steps;
  } else {
    // A step of at most 1/(4K) of the narrowest box side resolves every basis function.
    const double resolution = metres_per_unit_.minCoeff() / (4.0 * basis_.per_dimension());
    steps_ =
        std::clamp(static_cast<int>(std::ceil(setup.length / resolution)), kMinSteps, kMaxSteps);
  }
  step_bound_ = setup.length / steps_;
}

double ErgodicProblem::metric(const Eigen::MatrixXd& y) const {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(basis_.count()), values;
  for (Eigen::Index i = 0; i < y.rows(); ++i) {
    basis_.evaluate(y.row(i).transpose(), values);
    c += values;
  }
  return basis_.metric(c / static_cast<double>(y.rows()), phi_);
}

double ErgodicProblem::cost_and_gradients(const Eigen::MatrixXd& y, Eigen::MatrixXd* state,
                                          Eigen::MatrixXd* step) const {
  const int n = steps_;
  const int d = dimension();
  SEEK_CHECK(y.rows() == n + 1 && y.cols() == d);
  const double inverse_n = 1.0 / n;

  // Metric.
  Eigen::VectorXd c = Eigen::VectorXd::Zero(basis_.count()), values;
  for (int i = 0; i <= n; ++i) {
    basis_.evaluate(y.row(i).transpose(), values);
    c += values;
  }
  c /= static_cast<double>(n + 1);
  double cost = basis_.metric(c, phi_);

  // Barrier.
  const Eigen::ArrayXXd below = (-y.array()).max(0.0);
  const Eigen::ArrayXXd above = (y.array() - 1.0).max(0.0);
  cost += weights_.barrier * inverse_n * (below.square().sum() + above.square().sum());

  // Effort and speed bound on every step, in scaled metres.
  if (step) step->resize(n, d);
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd dx = (y.row(i + 1) - y.row(i)).transpose().cwiseProduct(metres_per_unit_);
    const double length = dx.norm();
    const double ratio = length / step_bound_;
    const double excess = ratio - 1.0;  // both ways: the path keeps the length it was asked for
    cost += inverse_n * (weights_.control * ratio * ratio + weights_.speed * excess * excess);
    if (step) {
      Eigen::VectorXd g = (2 * weights_.control * inverse_n / (step_bound_ * step_bound_)) *
                          dx.cwiseProduct(metres_per_unit_);
      if (length > 0) {
        g += (2 * weights_.speed * inverse_n * excess / (step_bound_ * length)) *
             dx.cwiseProduct(metres_per_unit_);
      }
      step->row(i) = g.transpose();
    }
  }

  if (state) {
    state->resize(n + 1, d);
    const Eigen::VectorXd weights =
        (2.0 / static_cast<double>(n + 1)) * basis_.weights().cwiseProduct(c - phi_);
    for (int i = 0; i <= n; ++i) {
      state->row(i) = basis_.weighted_gradient(weights, y.row(i).transpose()).transpose() +
                      (2 * weights_.barrier * inverse_n) * (above.row(i) - below.row(i)).matrix();
    }
  }
  return cost;
}

double ErgodicProblem::cost(const Eigen::MatrixXd& y) const {
  return cost_and_gradients(y, nullptr, nullptr);
}

double ErgodicProblem::cost_and_gradient(const Eigen::MatrixXd& y,
                                         Eigen::MatrixXd* gradient) const {
  Eigen::MatrixXd state, step;
  const double cost = cost_and_gradients(y, &state, &step);
  gradient->resize(y.rows(), y.cols());
  gradient->row(0).setZero();
  for (int i = 1; i <= steps_; ++i) {
    gradient->row(i) = state.row(i) + step.row(i - 1);
    if (i < steps_) gradient->row(i) -= step.row(i);
  }
  return cost;
}

Eigen::MatrixXd ErgodicProblem::smc() const {
  const int d = dimension();
  Eigen::MatrixXd y(steps_ + 1, d);
  y.row(0) = basis_.normalise(start_).transpose();
  Eigen::VectorXd error = -phi_, values;  // S_k: running sum of F_k(y) - phi_k
  basis_.evaluate(y.row(0).transpose(), values);
  error += values;
  // Until B says otherwise: head for the middle of the box.
  Eigen::VectorXd heading =
      (Eigen::VectorXd::Constant(d, 0.5) - y.row(0).transpose()).cwiseProduct(metres_per_unit_);
  if (heading.norm() == 0) heading = Eigen::VectorXd::Unit(d, 0);
  heading.normalize();
  for (int i = 1; i <= steps_; ++i) {
    const Eigen::VectorXd b =
        basis_.weighted_gradient(basis_.weights().cwiseProduct(error), y.row(i - 1).transpose());
    // Steepest descent of the metric in scaled metres: grad_x = grad_u / m.
    const Eigen::VectorXd direction = -b.cwiseQuotient(metres_per_unit_);
    if (direction.norm() > 1e-300) heading = direction.normalized();  // a zero B keeps the heading
    Eigen::VectorXd next =
        y.row(i - 1).transpose() + step_bound_ * heading.cwiseQuotient(metres_per_unit_);
    // Reflect off the box: at its walls every basis gradient vanishes, so clamping would stall.
    for (int a = 0; a < d; ++a) {
      if (next[a] < 0) {
        next[a] = std::min(-next[a], 1.0);
        heading[a] = -heading[a];
      } else if (next[a] > 1) {
        next[a] = std::max(2 - next[a], 0.0);
        heading[a] = -heading[a];
      }
    }
    y.row(i) = next.transpose();
    basis_.evaluate(next, values);
    error += values - phi_;
  }
  return y;
}

Eigen::MatrixXd ErgodicProblem::from_path(const Eigen::MatrixXd& path) const {
  const int d = dimension();
  Eigen::MatrixXd boxed(path.rows(), d);
  for (Eigen::Index i = 0; i < path.rows(); ++i) {
    for (int a = 0; a < d; ++a) {
      const Eigen::Index c = basis_.coordinates()[static_cast<size_t>(a)];
      boxed(i, a) = (path(i, c) - basis_.lower()[a]) / basis_.width()[a];
    }
  }
  return resample_by_arc_length(boxed, metres_per_unit_, steps_ + 1);
}

Eigen::MatrixXd ErgodicProblem::to_path(const Eigen::MatrixXd& y) const {
  Eigen::MatrixXd path = start_.transpose().replicate(y.rows(), 1);
  for (Eigen::Index i = 0; i < y.rows(); ++i) {
    for (int a = 0; a < dimension(); ++a) {
      path(i, basis_.coordinates()[static_cast<size_t>(a)]) =
          basis_.lower()[a] + y(i, a) * basis_.width()[a];
    }
  }
  path.row(0) = start_.transpose();
  return path;
}

namespace {

// The LQ descent direction of PTO for a linear, time-invariant integrator that acts on every
// coordinate alike: state dimension s (1: position; 2: position and velocity), one control.
//   min sum_i tr(a_i^T z_i) + b_i . v_i + q/2 |z_i|^2 + rho/2 |v_i|^2,  z_{i+1} = A z_i + B v_i,
//   z_0 = 0.
// a[i]: s x d linear state terms; b: n x d linear control terms. Returns z (per i, s x d).
std::vector<Eigen::MatrixXd> lq_descent(const Eigen::MatrixXd& a_matrix,
                                        const Eigen::VectorXd& b_vector,
                                        const std::vector<Eigen::MatrixXd>& a,
                                        const Eigen::MatrixXd& b,
                                        std::vector<Eigen::RowVectorXd>* controls) {
  const auto n = static_cast<int>(b.rows());
  const Eigen::Index s = a_matrix.rows();
  const Eigen::MatrixXd q = kDescentStateWeight * Eigen::MatrixXd::Identity(s, s);
  std::vector<Eigen::RowVectorXd> gain(static_cast<size_t>(n));         // K_i (1 x s)
  std::vector<Eigen::RowVectorXd> feedforward(static_cast<size_t>(n));  // k_i (1 x d)
  Eigen::MatrixXd p = q;
  Eigen::MatrixXd r = a[static_cast<size_t>(n)];
  for (int i = n - 1; i >= 0; --i) {
    const double m = kDescentControlWeight + b_vector.dot(p * b_vector);
    const Eigen::RowVectorXd btpa = b_vector.transpose() * p * a_matrix;
    const Eigen::RowVectorXd g = b.row(i) + b_vector.transpose() * r;
    gain[static_cast<size_t>(i)] = btpa / m;
    feedforward[static_cast<size_t>(i)] = g / m;
    const Eigen::MatrixXd atpb = a_matrix.transpose() * p * b_vector;
    r = a[static_cast<size_t>(i)] + a_matrix.transpose() * r -
        atpb * feedforward[static_cast<size_t>(i)];
    p = q + a_matrix.transpose() * p * a_matrix - atpb * btpa / m;
  }
  std::vector<Eigen::MatrixXd> z(static_cast<size_t>(n + 1), Eigen::MatrixXd::Zero(s, b.cols()));
  controls->assign(static_cast<size_t>(n), Eigen::RowVectorXd());
  for (int i = 0; i < n; ++i) {
    const Eigen::RowVectorXd v = -(gain[static_cast<size_t>(i)] * z[static_cast<size_t>(i)] +
                                   feedforward[static_cast<size_t>(i)]);
    (*controls)[static_cast<size_t>(i)] = v;
    z[static_cast<size_t>(i + 1)] = a_matrix * z[static_cast<size_t>(i)] + b_vector * v;
  }
  return z;
}

}  // namespace

OptimisationResult optimise_pto(const ErgodicProblem& problem, const Eigen::MatrixXd& initial,
                                int iterations, Integrator integrator,
                                const CancellationCheck& cancelled) {
  const int n = problem.steps();
  const int d = problem.dimension();
  SEEK_CHECK(initial.rows() == n + 1 && initial.cols() == d);
  const bool second_order = integrator == Integrator::kDouble;
  const Eigen::Index s = second_order ? 2 : 1;
  Eigen::MatrixXd a_matrix = Eigen::MatrixXd::Identity(s, s);
  Eigen::VectorXd b_vector = Eigen::VectorXd::Zero(s);
  if (second_order) {
    a_matrix(0, 1) = 1;  // y_{i+1} = y_i + w_i, w_{i+1} = w_i + acceleration_i
    b_vector[1] = 1;
  } else {
    b_vector[0] = 1;  // y_{i+1} = y_i + v_i
  }

  OptimisationResult result;
  result.y = initial;
  Eigen::MatrixXd state, step;
  double cost = problem.cost_and_gradients(result.y, &state, &step);
  result.initial_cost = cost;
  int stalled = 0;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    throw_if_cancelled(cancelled);
    result.iterations = iteration + 1;
    // Linear terms of the cost in the integrator's state and control.
    std::vector<Eigen::MatrixXd> a(static_cast<size_t>(n + 1), Eigen::MatrixXd::Zero(s, d));
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, d);
    for (int i = 0; i <= n; ++i) {
      a[static_cast<size_t>(i)].row(0) = state.row(i);
      if (second_order && i < n)
        a[static_cast<size_t>(i)].row(1) = step.row(i);  // the step is the velocity
    }
    if (!second_order) b = step;
    std::vector<Eigen::RowVectorXd> controls;
    const std::vector<Eigen::MatrixXd> z = lq_descent(a_matrix, b_vector, a, b, &controls);

    // The directional derivative and the position perturbation.
    Eigen::MatrixXd dy(n + 1, d);
    double slope = 0;
    for (int i = 0; i <= n; ++i) {
      dy.row(i) = z[static_cast<size_t>(i)].row(0);
      slope += (a[static_cast<size_t>(i)].array() * z[static_cast<size_t>(i)].array()).sum();
      if (i < n) slope += b.row(i).dot(controls[static_cast<size_t>(i)]);
    }
    if (!(slope < 0)) {
      result.converged = true;  // no descent direction left
      break;
    }
    // Scale the first trial so that no point moves more than one step bound.
    double largest = 0;
    for (int i = 1; i <= n; ++i)
      largest =
          std::max(largest, dy.row(i).transpose().cwiseProduct(problem.metres_per_unit()).norm());
    double gamma = largest > 0 ? problem.step_bound() / largest : 1.0;

    // Armijo backtracking; projection through the linear dynamics is y + gamma z itself.
    bool accepted = false;
    Eigen::MatrixXd trial;
    double trial_cost = cost;
    for (int attempt = 0; attempt < kArmijoTries; ++attempt, gamma *= kArmijoShrink) {
      trial = result.y + gamma * dy;
      trial_cost = problem.cost(trial);
      if (trial_cost <= cost + kArmijoDecrease * gamma * slope) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      result.converged = true;  // the metric stalled
      break;
    }
    const double improvement = cost - trial_cost;
    result.y = std::move(trial);
    cost = problem.cost_and_gradients(result.y, &state, &step);
    stalled = improvement < 1e-7 * std::max(cost, 1e-12) ? stalled + 1 : 0;
    if (stalled >= 3) {
      result.converged = true;
      break;
    }
  }
  result.final_cost = cost;
  return result;
}

OptimisationResult optimise_direct(const ErgodicProblem& problem, const Eigen::MatrixXd& initial,
                                   int iterations, const CancellationCheck& cancelled) {
  const int n = problem.steps();
  const int d = problem.dimension();
  SEEK_CHECK(initial.rows() == n + 1 && initial.cols() == d);
  struct Context {
    const ErgodicProblem& problem;
    const Eigen::RowVectorXd start;
    const CancellationCheck& cancelled;
    Eigen::MatrixXd best;
    double best_cost;
    int evaluations = 0;
    bool was_cancelled = false;
  } context{problem, initial.row(0), cancelled, initial, problem.cost(initial)};
  OptimisationResult result;
  result.initial_cost = context.best_cost;

  // Variables: rows 1..n of y, row-major.
  const auto objective = [](const std::vector<double>& x, std::vector<double>& grad,
                            void* data) -> double {
    auto* ctx = static_cast<Context*>(data);
    if (ctx->cancelled && ctx->cancelled()) {
      ctx->was_cancelled = true;
      throw nlopt::forced_stop();
    }
    const int steps = ctx->problem.steps(), dims = ctx->problem.dimension();
    Eigen::MatrixXd y(steps + 1, dims);
    y.row(0) = ctx->start;
    for (int i = 0; i < steps; ++i) {
      for (int a = 0; a < dims; ++a) y(i + 1, a) = x[static_cast<size_t>(i * dims + a)];
    }
    Eigen::MatrixXd gradient;
    const double cost = ctx->problem.cost_and_gradient(y, &gradient);
    if (!grad.empty()) {
      for (int i = 0; i < steps; ++i) {
        for (int a = 0; a < dims; ++a) grad[static_cast<size_t>(i * dims + a)] = gradient(i + 1, a);
      }
    }
    ++ctx->evaluations;
    if (cost < ctx->best_cost) {
      ctx->best_cost = cost;
      ctx->best = y;
    }
    return cost;
  };

  std::vector<double> x(static_cast<size_t>(n * d));
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < d; ++a) x[static_cast<size_t>(i * d + a)] = initial(i + 1, a);
  }
  nlopt::opt optimiser(nlopt::LD_LBFGS, static_cast<unsigned>(n * d));
  optimiser.set_min_objective(objective, &context);
  optimiser.set_maxeval(std::max(1, iterations));
  optimiser.set_ftol_rel(1e-10);
  double final_cost = 0;
  try {
    const nlopt::result status = optimiser.optimize(x, final_cost);
    result.converged = status == nlopt::FTOL_REACHED || status == nlopt::XTOL_REACHED ||
                       status == nlopt::SUCCESS || status == nlopt::STOPVAL_REACHED;
  } catch (const nlopt::roundoff_limited&) {
    result.converged = true;  // as good as double precision allows; the best iterate is kept
  } catch (const std::exception&) {
    // A stop from inside the objective surfaces as forced_stop or as a generic failure,
    // depending on where L-BFGS was; either way the best iterate so far is kept.
    if (context.was_cancelled) throw CancelledError("planning was cancelled (deadline or client)");
  }
  result.y = context.best;
  result.final_cost = context.best_cost;
  result.iterations = context.evaluations;
  return result;
}

}  // namespace seek::plan

namespace seek::plan {

GeometricPath ergodic_path(const learn::Skill& skill, const ErgodicOptions& options,
                           const Eigen::VectorXd& start, std::uint64_t seed,
                           const CancellationCheck& cancelled) {
  ErgodicProblemSetup setup;
  setup.coefficients = options.coefficients;
  setup.steps = options.steps;
  setup.weights = options.weights;
  setup.length = options.length > 0
                     ? options.length
                     : reference_tshix_length(skill, options.match_samples, start, seed, cancelled);
  if (!(setup.length > 0)) throw InputError("ergodic.length", "the path would have no length");
  const ErgodicProblem problem(skill, start, setup);

  Eigen::MatrixXd initial;
  if (options.algorithm == ErgodicAlgorithm::kSmc ||
      options.initialisation == ErgodicInitialisation::kSmc) {
    initial = problem.smc();
  } else {
    TshixOptions tshix;
    tshix.samples = options.match_samples;
    initial = problem.from_path(tshix_path(skill, tshix, start, seed, cancelled).path);
  }
  throw_if_cancelled(cancelled);

  Eigen::MatrixXd y;
  switch (options.algorithm) {
    case ErgodicAlgorithm::kSmc:
      y = std::move(initial);
      break;
    case ErgodicAlgorithm::kPto:
      y = optimise_pto(problem, initial, options.iterations, options.integrator, cancelled).y;
      break;
    case ErgodicAlgorithm::kDirect:
      y = optimise_direct(problem, initial, options.iterations, cancelled).y;
      break;
  }
  GeometricPath out;
  out.path = problem.to_path(y);
  return out;
}

}  // namespace seek::plan
