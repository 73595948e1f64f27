#include "services/planner/learn/refine.h"

#include <cmath>

#include "services/base/error.h"

namespace seek::learn {
namespace {

constexpr int kMaxIterations = 200;
constexpr double kConvergence = 1e-10;  // largest change of a responsibility

// The refined mixture for given responsibilities (n x K).
GaussianMixture update(const GaussianMixture& prior, const Eigen::MatrixXd& x,
                       const Eigen::VectorXd& w, const Eigen::MatrixXd& r, double strength,
                       int moving) {
  GaussianMixture out;
  const double total = strength + w.sum();
  for (std::size_t k = 0; k < prior.components.size(); ++k) {
    const GaussianComponent& p = prior.components[k];
    const double a = strength * p.weight;
    const Eigen::VectorXd wr = w.cwiseProduct(r.col(static_cast<Eigen::Index>(k)));
    const double n = wr.sum();
    GaussianComponent c;
    c.weight = (a + n) / total;
    if (a + n <= 0) {  // a component the prior gives no weight and no data reached
      c.mean = p.mean;
      c.covariance = p.covariance;
      out.components.push_back(std::move(c));
      continue;
    }
    Eigen::VectorXd xbar = Eigen::VectorXd::Zero(p.mean.size());
    Eigen::MatrixXd scatter = Eigen::MatrixXd::Zero(p.mean.size(), p.mean.size());
    if (n > 0) {
      xbar = (x.transpose() * wr) / n;
      const Eigen::MatrixXd centred = x.rowwise() - xbar.transpose();
      scatter = centred.transpose() * wr.asDiagonal() * centred;
    }
    const double kappa = a + n;
    const double nu = a + moving + 1 + n;
    const Eigen::VectorXd shift = xbar - p.mean;
    const Eigen::MatrixXd psi =
        a * p.covariance + scatter + (n > 0 ? a * n / kappa : 0.0) * shift * shift.transpose();
    c.mean = (a * p.mean + n * xbar) / kappa;
    c.covariance = psi * ((kappa + 1) / (kappa * (nu - moving - 1)));
    c.covariance = 0.5 * (c.covariance + c.covariance.transpose());
    out.components.push_back(std::move(c));
  }
  return out;
}

Eigen::MatrixXd responsibilities(const GaussianMixture& mixture, const Eigen::MatrixXd& x) {
  const MixtureDensity density(mixture);
  Eigen::MatrixXd r(x.rows(), static_cast<Eigen::Index>(mixture.components.size()));
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    r.row(i) = density.responsibilities(x.row(i).transpose()).transpose();
  return r;
}

}  // namespace

RefinedExploration refine_exploration(const GaussianMixture& prior, const Eigen::MatrixXd& found,
                                      const std::vector<bool>& moving,
                                      const RefineSettings& settings) {
  if (!(settings.prior_strength > 0) || !std::isfinite(settings.prior_strength))
    throw InputError("prior_strength", "must be a positive number of found positions");
  const Eigen::Index d = prior.dimension();
  if (found.rows() > 0 && found.cols() != d)
    throw InputError("found positions", "need " + std::to_string(d) + " coordinates each");
  Eigen::MatrixXd x = found;
  int moving_count = 0;
  for (Eigen::Index j = 0; j < d; ++j) {
    if (moving[static_cast<std::size_t>(j)]) {
      ++moving_count;
    } else {
      x.col(j).setConstant(prior.components[0].mean[j]);  // degenerate: held where the prior is
    }
  }
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    if (!x.row(i).allFinite())
      throw InputError("found positions[" + std::to_string(i) + "]", "must be finite");
  }
  const Eigen::Index n = x.rows();
  Eigen::VectorXd w(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double age = static_cast<double>(n - 1 - i);
    w[i] = settings.half_life > 0 ? std::exp2(-age / settings.half_life) : 1.0;
  }

  RefinedExploration out;
  out.weight = w.sum();
  const auto k = static_cast<Eigen::Index>(prior.components.size());
  Eigen::MatrixXd r = k == 1 ? Eigen::MatrixXd::Ones(n, 1) : responsibilities(prior, x);
  out.mixture = update(prior, x, w, r, settings.prior_strength, moving_count);
  for (out.iterations = 1; k > 1 && n > 0 && out.iterations < kMaxIterations; ++out.iterations) {
    const Eigen::MatrixXd next = responsibilities(out.mixture, x);
    const double change = (next - r).cwiseAbs().maxCoeff();
    r = next;
    out.mixture = update(prior, x, w, r, settings.prior_strength, moving_count);
    if (change < kConvergence) break;
  }
  return out;
}

Skill refine_skill(const Skill& current, const Eigen::MatrixXd& found, Evidence evidence,
                   const RefineSettings& settings, const std::string& family) {
  const bool refined_before = current.lineage.generation > 0;
  const GaussianMixture& prior =
      refined_before ? current.lineage.prior : current.exploration.mixture;
  std::vector<bool> moving(current.motion.size(), true);
  for (std::size_t j = 0; j < current.motion.size(); ++j) {
    for (Channel c : current.exploration.degenerate)
      moving[j] = moving[j] && c != current.motion[j];
  }
  const RefinedExploration refined = refine_exploration(prior, found, moving, settings);

  Skill next = current;
  next.id.clear();
  next.exploration.mixture = refined.mixture;
  next.exploration.selected_by_bic = false;
  next.exploration.bic.clear();
  Lineage& lineage = next.lineage;
  lineage.family = !family.empty()                   ? family
                   : !current.lineage.family.empty() ? current.lineage.family
                                                     : current.id;
  lineage.generation = current.lineage.generation + 1;
  lineage.parent_id = current.id;
  lineage.prior_id = refined_before ? current.lineage.prior_id : current.id;
  lineage.prior = prior;
  evidence.found_positions = static_cast<std::uint32_t>(found.rows());
  evidence.weight = refined.weight;
  evidence.prior_strength = settings.prior_strength;
  evidence.half_life = std::max(0.0, settings.half_life);
  lineage.evidence = std::move(evidence);
  return next;
}

}  // namespace seek::learn
