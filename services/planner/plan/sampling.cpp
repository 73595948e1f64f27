#include "services/planner/plan/sampling.h"

#include <Eigen/Cholesky>
#include <vector>

#include "services/base/error.h"

namespace seek::plan {
namespace {

// The coordinates with positive variance in some component.
std::vector<Eigen::Index> active_coordinates(const learn::GaussianMixture& mixture) {
  std::vector<Eigen::Index> active;
  for (Eigen::Index i = 0; i < mixture.dimension(); ++i) {
    for (const learn::GaussianComponent& c : mixture.components) {
      if (c.covariance(i, i) > 0) {
        active.push_back(i);
        break;
      }
    }
  }
  return active;
}

Eigen::MatrixXd select(const Eigen::MatrixXd& m, const std::vector<Eigen::Index>& idx) {
  Eigen::MatrixXd out(idx.size(), idx.size());
  for (size_t a = 0; a < idx.size(); ++a) {
    for (size_t b = 0; b < idx.size(); ++b) out(a, b) = m(idx[a], idx[b]);
  }
  return out;
}

Eigen::VectorXd select(const Eigen::VectorXd& v, const std::vector<Eigen::Index>& idx) {
  Eigen::VectorXd out(idx.size());
  for (size_t a = 0; a < idx.size(); ++a) out[static_cast<Eigen::Index>(a)] = v[idx[a]];
  return out;
}

// Inverse of a covariance on the active coordinates; a singular one gets the smallest relative
// jitter that makes it regular (products of rank-deficient Gaussians are rare and degenerate).
Eigen::MatrixXd regular_inverse(const Eigen::MatrixXd& s) {
  Eigen::LLT<Eigen::MatrixXd> llt(s);
  const double scale = std::max(s.diagonal().maxCoeff(), 1e-300);
  for (double jitter = 1e-12; llt.info() != Eigen::Success; jitter *= 10) {
    SEEK_CHECK(jitter < 1);
    llt.compute(s + jitter * scale * Eigen::MatrixXd::Identity(s.rows(), s.cols()));
  }
  return llt.solve(Eigen::MatrixXd::Identity(s.rows(), s.cols()));
}

}  // namespace

learn::GaussianMixture squared_mixture(const learn::GaussianMixture& mixture) {
  SEEK_CHECK(!mixture.components.empty());
  learn::GaussianMixture out;
  if (mixture.components.size() == 1) {
    const learn::GaussianComponent& c = mixture.components[0];
    out.components.push_back({1.0, c.mean, 0.5 * c.covariance});
    return out;
  }
  const std::vector<Eigen::Index> active = active_coordinates(mixture);
  const Eigen::Index d = mixture.dimension();
  std::vector<Eigen::MatrixXd> inverses;
  for (const learn::GaussianComponent& c : mixture.components) {
    inverses.push_back(regular_inverse(select(c.covariance, active)));
  }
  double total = 0;
  for (size_t k = 0; k < mixture.components.size(); ++k) {
    for (size_t l = 0; l < mixture.components.size(); ++l) {
      const learn::GaussianComponent& a = mixture.components[k];
      const learn::GaussianComponent& b = mixture.components[l];
      const Eigen::VectorXd mu_a = select(a.mean, active);
      const Eigen::VectorXd mu_b = select(b.mean, active);
      const Eigen::MatrixXd s_ab = regular_inverse(inverses[k] + inverses[l]);
      const Eigen::VectorXd mu_ab = s_ab * (inverses[k] * mu_a + inverses[l] * mu_b);
      const learn::PreparedGaussian overlap(
          mu_b, select(a.covariance, active) + select(b.covariance, active));
      const double weight = a.weight * b.weight * std::exp(overlap.log_density(mu_a));
      learn::GaussianComponent product{weight, a.mean, Eigen::MatrixXd::Zero(d, d)};
      for (size_t i = 0; i < active.size(); ++i) {
        product.mean[active[i]] = mu_ab[static_cast<Eigen::Index>(i)];
        for (size_t j = 0; j < active.size(); ++j) {
          product.covariance(active[i], active[j]) =
              s_ab(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        }
      }
      total += weight;
      out.components.push_back(std::move(product));
    }
  }
  SEEK_CHECK(total > 0);
  for (learn::GaussianComponent& c : out.components) c.weight /= total;
  return out;
}

learn::GaussianMixture sampling_distribution(const learn::GaussianMixture& exploration,
                                             SamplingTarget target) {
  return target == SamplingTarget::kCoverageMatched ? squared_mixture(exploration) : exploration;
}

Eigen::MatrixXd sample_mixture(const learn::GaussianMixture& mixture, int count, Random& random) {
  SEEK_CHECK(count >= 0 && !mixture.components.empty());
  const Eigen::Index d = mixture.dimension();
  std::vector<learn::PreparedGaussian> components;
  std::vector<double> cumulative;
  double running = 0;
  for (const learn::GaussianComponent& c : mixture.components) {
    components.emplace_back(c.mean, c.covariance);
    running += c.weight;
    cumulative.push_back(running);
  }
  Eigen::MatrixXd out(count, d);
  Eigen::VectorXd z;
  for (int i = 0; i < count; ++i) {
    size_t k = 0;
    if (components.size() > 1) {
      const double u = random.uniform() * running;
      while (k + 1 < cumulative.size() && u >= cumulative[k]) ++k;
    }
    const learn::PreparedGaussian& g = components[k];
    z.resize(g.root().cols());
    for (Eigen::Index j = 0; j < z.size(); ++j) z[j] = random.normal();
    out.row(i) = (g.mean() + g.root() * z).transpose();
  }
  return out;
}

}  // namespace seek::plan
