#include "services/planner/learn/refine.h"

#include <cmath>

#include "services/base/error.h"

namespace seek::learn {
namespace {

constexpr int kMaxIterations = 200;
constexpr double kConvergence = 1e-10;  // largest change of a responsibility or a miss's share

// Weighted sufficient statistics of one component: sum w r, sum w r x, sum w r x x^T.
struct Statistics {
  double count = 0;
  Eigen::VectorXd sum;
  Eigen::MatrixXd second;
};

std::vector<Statistics> zero_statistics(std::size_t components, Eigen::Index d) {
  return std::vector<Statistics>(components,
                                 {0.0, Eigen::VectorXd::Zero(d), Eigen::MatrixXd::Zero(d, d)});
}

// The found positions' statistics for given responsibilities (n x K).
std::vector<Statistics> found_statistics(const Eigen::MatrixXd& x, const Eigen::VectorXd& w,
                                         const Eigen::MatrixXd& r) {
  std::vector<Statistics> out = zero_statistics(static_cast<std::size_t>(r.cols()), x.cols());
  for (Eigen::Index k = 0; k < r.cols(); ++k) {
    const Eigen::VectorXd wr = w.cwiseProduct(r.col(k));
    Statistics& s = out[static_cast<std::size_t>(k)];
    s.count = wr.sum();
    s.sum = x.transpose() * wr;
    s.second = x.transpose() * wr.asDiagonal() * x;
  }
  return out;
}

// The refined mixture for given statistics: the law of refine.h per component.
GaussianMixture update(const GaussianMixture& prior, const std::vector<Statistics>& stats,
                       double total_weight, double strength, int moving) {
  GaussianMixture out;
  const double total = strength + total_weight;
  for (std::size_t k = 0; k < prior.components.size(); ++k) {
    const GaussianComponent& p = prior.components[k];
    const double a = strength * p.weight;
    const double n = stats[k].count;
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
      xbar = stats[k].sum / n;
      scatter = stats[k].second - n * xbar * xbar.transpose();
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
  // The weights sum to 1 by the law; a miss's share is a quotient, so make it exact.
  double sum = 0;
  for (const GaussianComponent& c : out.components) sum += c.weight;
  for (GaussianComponent& c : out.components) c.weight /= sum;
  return out;
}

Eigen::MatrixXd responsibilities(const GaussianMixture& mixture, const Eigen::MatrixXd& x) {
  const MixtureDensity density(mixture);
  Eigen::MatrixXd r(x.rows(), static_cast<Eigen::Index>(mixture.components.size()));
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    r.row(i) = density.responsibilities(x.row(i).transpose()).transpose();
  return r;
}

// A miss's points where its likelihood is below 1, gathered once for the E-step.
struct PreparedMiss {
  Eigen::VectorXi index;   // quadrature points
  Eigen::VectorXd missed;  // 1 - L there: the share of the prior's mass the miss removes
  Eigen::MatrixXd points;  // their coordinates, one per row
};

std::vector<PreparedMiss> prepare(const MissEvidence& evidence) {
  std::vector<PreparedMiss> out;
  for (const MissEvidence::Miss& m : evidence.misses) {
    PreparedMiss p;
    const auto n = static_cast<Eigen::Index>(m.below_one.size());
    p.index.resize(n);
    p.missed.resize(n);
    p.points.resize(n, evidence.points.cols());
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& [g, likelihood] = m.below_one[static_cast<std::size_t>(i)];
      p.index[i] = static_cast<int>(g);
      p.missed[i] = 1 - likelihood;
      p.points.row(i) = evidence.points.row(g);
    }
    out.push_back(std::move(p));
  }
  return out;
}

// The E-step for the misses: adds each miss's expected statistics, weighted, to `stats`. Under
// the mixture q, a_k(g) = pi_k N_k(x_g) vol_g; a miss's posterior is a_k(g) L(g) / Z. Its
// totals are the quadrature's over all points less the corrections (1 - L) where L < 1, so a
// miss costs only the points its path came near. Returns each miss's share of the
// quadrature's mass under q (Z / sum a), for the convergence test.
Eigen::VectorXd add_miss_statistics(const GaussianMixture& q, const MissEvidence& evidence,
                                    const std::vector<PreparedMiss>& prepared,
                                    const Eigen::VectorXd& miss_weights,
                                    std::vector<Statistics>& stats) {
  const Eigen::MatrixXd& x = evidence.points;
  const auto components = q.components.size();
  Eigen::MatrixXd a(x.rows(), static_cast<Eigen::Index>(components));
  for (std::size_t k = 0; k < components; ++k) {
    const GaussianComponent& c = q.components[k];
    GaussianMixture single;
    single.components.push_back({1.0, c.mean, c.covariance});
    const MixtureDensity density(single);
    for (Eigen::Index g = 0; g < x.rows(); ++g) {
      a(g, static_cast<Eigen::Index>(k)) =
          c.weight * std::exp(density.log_density(x.row(g).transpose())) * evidence.volume[g];
    }
  }
  const std::vector<Statistics> whole = found_statistics(x, Eigen::VectorXd::Ones(x.rows()), a);
  double whole_mass = 0;
  for (const Statistics& s : whole) whole_mass += s.count;
  Eigen::VectorXd share(static_cast<Eigen::Index>(prepared.size()));
  std::vector<Statistics> miss = whole;
  for (std::size_t j = 0; j < prepared.size(); ++j) {
    const PreparedMiss& p = prepared[j];
    double z = 0;
    for (std::size_t k = 0; k < components; ++k) {
      const Eigen::VectorXd removed =
          a.col(static_cast<Eigen::Index>(k))(p.index).cwiseProduct(p.missed);
      miss[k].count = whole[k].count - removed.sum();
      miss[k].sum = whole[k].sum - p.points.transpose() * removed;
      miss[k].second = whole[k].second - p.points.transpose() * removed.asDiagonal() * p.points;
      z += miss[k].count;
    }
    if (!(z > 0) || !(whole_mass > 0)) {
      throw InputError("misses[" + std::to_string(j) + "]",
                       "leaves the hole nowhere on the quadrature: its path covered all of it");
    }
    share[static_cast<Eigen::Index>(j)] = z / whole_mass;
    const double scale = miss_weights[static_cast<Eigen::Index>(j)] / z;
    for (std::size_t k = 0; k < components; ++k) {
      stats[k].count += scale * miss[k].count;
      stats[k].sum += scale * miss[k].sum;
      stats[k].second += scale * miss[k].second;
    }
  }
  return share;
}

void check_misses(const MissEvidence& evidence, Eigen::Index d, Eigen::Index found) {
  if (evidence.misses.empty()) return;
  if (evidence.points.cols() != d || evidence.volume.size() != evidence.points.rows() ||
      evidence.points.rows() == 0) {
    throw InputError("misses", "need a quadrature with " + std::to_string(d) +
                                   " coordinates per point and a volume for each");
  }
  for (std::size_t j = 0; j < evidence.misses.size(); ++j) {
    const MissEvidence::Miss& m = evidence.misses[j];
    const std::string at = "misses[" + std::to_string(j) + "]";
    if (m.found_before < 0 || m.found_before > found ||
        (j > 0 && m.found_before < evidence.misses[j - 1].found_before))
      throw InputError(at + ".found_before", "must count the found positions before it, in order");
    for (const auto& [g, l] : m.below_one) {
      if (g < 0 || g >= evidence.points.rows())
        throw InputError(at, "names a quadrature point that does not exist");
      if (!(l >= 0 && l <= 1)) throw InputError(at, "has a likelihood outside [0, 1]");
    }
  }
}

}  // namespace

const GaussianMixture& refinement_prior(const Skill& current) {
  return current.lineage.generation > 0 ? current.lineage.prior : current.exploration.mixture;
}

RefinedExploration refine_exploration(const GaussianMixture& prior, const Eigen::MatrixXd& found,
                                      const std::vector<bool>& moving,
                                      const RefineSettings& settings, const MissEvidence& misses) {
  if (!(settings.prior_strength > 0) || !std::isfinite(settings.prior_strength))
    throw InputError("prior_strength", "must be a positive number of found positions");
  const Eigen::Index d = prior.dimension();
  if (found.rows() > 0 && found.cols() != d)
    throw InputError("found positions", "need " + std::to_string(d) + " coordinates each");
  check_misses(misses, d, found.rows());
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
  // Ages over found positions and misses together: the outcomes after each.
  const Eigen::Index n = x.rows();
  const auto m = static_cast<Eigen::Index>(misses.misses.size());
  auto weight_of = [&](Eigen::Index age) {
    return settings.half_life > 0 ? std::exp2(-static_cast<double>(age) / settings.half_life) : 1.0;
  };
  Eigen::VectorXd w(n), miss_weights(m);
  for (Eigen::Index i = 0, j = 0; i < n; ++i) {
    while (j < m && misses.misses[static_cast<std::size_t>(j)].found_before <= i) ++j;
    w[i] = weight_of((n - 1 - i) + (m - j));  // later found positions, then later misses
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::Index before = misses.misses[static_cast<std::size_t>(j)].found_before;
    miss_weights[j] = weight_of((n - before) + (m - 1 - j));
  }

  RefinedExploration out;
  out.miss_weight = miss_weights.sum();
  out.weight = w.sum() + out.miss_weight;
  const auto k = static_cast<Eigen::Index>(prior.components.size());
  // E-step under `q`, M-step from the prior: the refined mixture and what it was made from.
  Eigen::MatrixXd r = k == 1 ? Eigen::MatrixXd::Ones(n, 1) : responsibilities(prior, x);
  Eigen::VectorXd share = Eigen::VectorXd::Ones(m);
  const std::vector<PreparedMiss> prepared = prepare(misses);
  auto step = [&](const GaussianMixture& q) {
    std::vector<Statistics> stats = found_statistics(x, w, r);
    if (m > 0) share = add_miss_statistics(q, misses, prepared, miss_weights, stats);
    return update(prior, stats, out.weight, settings.prior_strength, moving_count);
  };
  out.mixture = step(prior);
  const bool iterate = (k > 1 && n > 0) || m > 0;
  for (out.iterations = 1; iterate && out.iterations < kMaxIterations; ++out.iterations) {
    const Eigen::MatrixXd next_r = k == 1 ? r : responsibilities(out.mixture, x);
    const Eigen::VectorXd last_share = share;
    double change = n > 0 ? (next_r - r).cwiseAbs().maxCoeff() : 0.0;
    r = next_r;
    out.mixture = step(out.mixture);
    if (m > 0) change = std::max(change, (share - last_share).cwiseAbs().maxCoeff());
    if (change < kConvergence) break;
  }
  return out;
}

Skill refine_skill(const Skill& current, const Eigen::MatrixXd& found, Evidence evidence,
                   const RefineSettings& settings, const std::string& family,
                   const MissEvidence& misses) {
  const bool refined_before = current.lineage.generation > 0;
  const GaussianMixture& prior = refinement_prior(current);
  std::vector<bool> moving(current.motion.size(), true);
  for (std::size_t j = 0; j < current.motion.size(); ++j) {
    for (Channel c : current.exploration.degenerate)
      moving[j] = moving[j] && c != current.motion[j];
  }
  const RefinedExploration refined = refine_exploration(prior, found, moving, settings, misses);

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
  evidence.misses = static_cast<std::uint32_t>(misses.misses.size());
  evidence.weight = refined.weight;
  evidence.prior_strength = settings.prior_strength;
  evidence.half_life = std::max(0.0, settings.half_life);
  lineage.evidence = std::move(evidence);
  return next;
}

}  // namespace seek::learn
