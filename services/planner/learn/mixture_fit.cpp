#include "services/planner/learn/mixture_fit.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <numbers>

#include "services/base/error.h"
#include "services/base/random.h"

namespace seek::learn {
namespace {

constexpr Eigen::Index kChunkRows = 512;
constexpr int kLloydIterations = 20;
// Restarts are compared on at most this many random rows; the best is refined on all of them.
constexpr Eigen::Index kInitialisationRows = 4096;
const double kLog2Pi = std::log(2 * std::numbers::pi);

// ---- data preparation ---------------------------------------------------------------------

// Column means and standard deviations (divisor n), summed in a fixed order.
void column_moments(const Eigen::MatrixXd& data, Eigen::VectorXd& mean, Eigen::VectorXd& std) {
  const auto n = static_cast<double>(data.rows());
  mean = data.colwise().sum().transpose() / n;
  std.resize(data.cols());
  for (Eigen::Index c = 0; c < data.cols(); ++c) {
    std[c] = std::sqrt((data.col(c).array() - mean[c]).square().sum() / n);
  }
}

// The data reduced to its non-degenerate coordinates and centred on their mean.
struct ActiveData {
  Eigen::MatrixXd centred;           // n x d_active
  std::vector<Eigen::Index> active;  // full-space index of each active column
  std::vector<Eigen::Index> degenerate;
  Eigen::VectorXd full_mean;        // d
  Eigen::VectorXd active_variance;  // d_active
};

ActiveData prepare_data(const Eigen::MatrixXd& data, const MixtureFitOptions& options) {
  ActiveData out;
  Eigen::VectorXd std;
  column_moments(data, out.full_mean, std);
  for (Eigen::Index c = 0; c < data.cols(); ++c) {
    const double threshold =
        options.degenerate_std.size() == data.cols() ? options.degenerate_std[c] : 0.0;
    (std[c] > threshold ? out.active : out.degenerate).push_back(c);
  }
  const auto d = static_cast<Eigen::Index>(out.active.size());
  out.centred.resize(data.rows(), d);
  out.active_variance.resize(d);
  for (Eigen::Index a = 0; a < d; ++a) {
    const Eigen::Index c = out.active[static_cast<size_t>(a)];
    out.centred.col(a) = data.col(c).array() - out.full_mean[c];
    out.active_variance[a] = std[c] * std[c];
  }
  return out;
}

Eigen::VectorXd regularisation_for(const ActiveData& data, const MixtureFitOptions& options,
                                   Eigen::Index full_dimension) {
  if (options.absolute_regularisation.size() == full_dimension) {
    Eigen::VectorXd reg(data.active.size());
    for (size_t a = 0; a < data.active.size(); ++a) {
      reg[static_cast<Eigen::Index>(a)] = options.absolute_regularisation[data.active[a]];
    }
    return reg;
  }
  return options.relative_regularisation * data.active_variance;
}

// The mixture on active, centred coordinates embedded back into the full space.
GaussianMixture embed(const GaussianMixture& active_mixture, const ActiveData& data) {
  const Eigen::Index d = data.full_mean.size();
  GaussianMixture out;
  for (const GaussianComponent& c : active_mixture.components) {
    GaussianComponent full{c.weight, data.full_mean, Eigen::MatrixXd::Zero(d, d)};
    for (size_t a = 0; a < data.active.size(); ++a) {
      full.mean[data.active[a]] += c.mean[static_cast<Eigen::Index>(a)];
      for (size_t b = 0; b < data.active.size(); ++b) {
        full.covariance(data.active[a], data.active[b]) =
            c.covariance(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
      }
    }
    out.components.push_back(std::move(full));
  }
  return out;
}

// ---- EM in sufficient statistics ----------------------------------------------------------

// What the E-step needs of one component: log pi_k - 0.5 log det(2 pi S_k) and the upper
// triangular P_k with S_k^-1 = P_k P_k^T, so that the Mahalanobis term is |x P_k - mu_k P_k|^2.
struct ComponentKernel {
  double log_scale = 0;
  Eigen::MatrixXd precision_root;
  Eigen::RowVectorXd shifted_mean;
};

std::vector<ComponentKernel> prepare_kernels(const GaussianMixture& mixture) {
  std::vector<ComponentKernel> kernels;
  for (const GaussianComponent& c : mixture.components) {
    const Eigen::Index d = c.mean.size();
    Eigen::MatrixXd covariance = c.covariance;
    Eigen::LLT<Eigen::MatrixXd> llt(covariance);
    // A singular start (no regularisation) gets the smallest jitter that makes it regular.
    for (double jitter = 1e-12; llt.info() != Eigen::Success; jitter *= 10) {
      SEEK_CHECK(jitter < 1);
      const double scale = std::max(covariance.diagonal().mean(), 1e-300);
      llt.compute(covariance + jitter * scale * Eigen::MatrixXd::Identity(d, d));
    }
    const Eigen::MatrixXd lower = llt.matrixL();
    const Eigen::MatrixXd lower_inverse =
        lower.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(d, d));
    ComponentKernel kernel;
    kernel.precision_root = lower_inverse.transpose();
    kernel.shifted_mean = c.mean.transpose() * kernel.precision_root;
    const double log_det = 2 * lower.diagonal().array().log().sum();
    kernel.log_scale = std::log(c.weight) - 0.5 * (static_cast<double>(d) * kLog2Pi + log_det);
    kernels.push_back(std::move(kernel));
  }
  return kernels;
}

struct SufficientStatistics {
  Eigen::VectorXd count;                 // sum_i r_ik
  Eigen::MatrixXd sum;                   // d x K: sum_i r_ik x_i
  std::vector<Eigen::MatrixXd> scatter;  // d x d per k: sum_i r_ik x_i x_i^T (lower half)
  double log_likelihood = 0;             // sum_i log p(x_i)

  SufficientStatistics(Eigen::Index d, Eigen::Index k)
      : count(Eigen::VectorXd::Zero(k)),
        sum(Eigen::MatrixXd::Zero(d, k)),
        scatter(static_cast<size_t>(k), Eigen::MatrixXd::Zero(d, d)) {}
};

// Adds the weighted moments of rows [first, first + rows) of `x` with weights r (rows x K).
void add_moments(const Eigen::MatrixXd& x, Eigen::Index first,
                 const Eigen::Ref<const Eigen::MatrixXd>& r, SufficientStatistics& stats) {
  const Eigen::Index rows = r.rows();
  const Eigen::Index d = x.cols();
  Eigen::VectorXd weighted(rows);
  for (Eigen::Index k = 0; k < r.cols(); ++k) {
    stats.count[k] += r.col(k).sum();
    for (Eigen::Index a = 0; a < d; ++a) {
      weighted = r.col(k).cwiseProduct(x.col(a).segment(first, rows));
      stats.sum(a, k) += weighted.sum();
      for (Eigen::Index b = 0; b <= a; ++b) {
        stats.scatter[static_cast<size_t>(k)](a, b) += weighted.dot(x.col(b).segment(first, rows));
      }
    }
  }
}

// |x_i P - mu P|^2 for rows [first, first + rows) of x, written to out. P is upper triangular.
// For small dimensions the whole row stays in registers and the compiler vectorises across rows;
// either way each row's sum runs in the same order.
template <int D>
void squared_projection_fixed(const Eigen::MatrixXd& x, Eigen::Index first, Eigen::Index rows,
                              const ComponentKernel& kernel, double* out) {
  const double* columns[D];
  double p[D][D];
  double shift[D];
  for (int l = 0; l < D; ++l) {
    columns[l] = x.col(l).data() + first;
    shift[l] = kernel.shifted_mean[l];
    for (int j = 0; j < D; ++j) p[l][j] = kernel.precision_root(l, j);
  }
  for (Eigen::Index i = 0; i < rows; ++i) {
    double sum = 0;
#pragma GCC unroll 8
    for (int j = 0; j < D; ++j) {
      double y = -shift[j];
#pragma GCC unroll 8
      for (int l = 0; l < D; ++l) {
        if (l <= j) y += columns[l][i] * p[l][j];
      }
      sum += y * y;
    }
    out[i] = sum;
  }
}

void squared_projection(const Eigen::MatrixXd& x, Eigen::Index first, Eigen::Index rows,
                        const ComponentKernel& kernel, double* out, Eigen::ArrayXd& scratch) {
  switch (x.cols()) {
    case 1:
      return squared_projection_fixed<1>(x, first, rows, kernel, out);
    case 2:
      return squared_projection_fixed<2>(x, first, rows, kernel, out);
    case 3:
      return squared_projection_fixed<3>(x, first, rows, kernel, out);
    case 4:
      return squared_projection_fixed<4>(x, first, rows, kernel, out);
    case 5:
      return squared_projection_fixed<5>(x, first, rows, kernel, out);
    case 6:
      return squared_projection_fixed<6>(x, first, rows, kernel, out);
    case 7:
      return squared_projection_fixed<7>(x, first, rows, kernel, out);
    case 8:
      return squared_projection_fixed<8>(x, first, rows, kernel, out);
    default:
      break;
  }
  Eigen::Map<Eigen::ArrayXd> result(out, rows);
  result.setZero();
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    auto y = scratch.head(rows);
    y = -kernel.shifted_mean[j];
    for (Eigen::Index l = 0; l <= j; ++l) {
      y += x.col(l).segment(first, rows).array() * kernel.precision_root(l, j);
    }
    result += y.square();
  }
}

// E-step over all rows under `kernels`; also accumulates the M-step's statistics if asked.
// Everything runs on contiguous columns of a chunk (vectorised, in a fixed order).
SufficientStatistics expectation(const Eigen::MatrixXd& x,
                                 const std::vector<ComponentKernel>& kernels, bool accumulate) {
  const Eigen::Index n = x.rows();
  const Eigen::Index d = x.cols();
  const auto k_count = static_cast<Eigen::Index>(kernels.size());
  SufficientStatistics stats(d, k_count);
  Eigen::ArrayXXd log_p(kChunkRows, k_count);
  Eigen::ArrayXd projected(kChunkRows);
  Eigen::ArrayXd top(kChunkRows);
  Eigen::ArrayXd total(kChunkRows);
  for (Eigen::Index first = 0; first < n; first += kChunkRows) {
    const Eigen::Index rows = std::min(kChunkRows, n - first);
    auto chunk = log_p.topRows(rows);
    // log pi_k N(x | k) = log_scale_k - |x P_k - mu_k P_k|^2 / 2.
    for (Eigen::Index k = 0; k < k_count; ++k) {
      const ComponentKernel& kernel = kernels[static_cast<size_t>(k)];
      auto column = chunk.col(k);
      squared_projection(x, first, rows, kernel, column.data(), projected);
      column = kernel.log_scale - 0.5 * column;
    }
    // Responsibilities by log-sum-exp: one exp per entry.
    auto chunk_top = top.head(rows);
    chunk_top = chunk.col(0);
    for (Eigen::Index k = 1; k < k_count; ++k) chunk_top = chunk_top.max(chunk.col(k));
    auto chunk_total = total.head(rows);
    chunk_total.setZero();
    for (Eigen::Index k = 0; k < k_count; ++k) {
      chunk.col(k) = (chunk.col(k) - chunk_top).exp();
      chunk_total += chunk.col(k);
    }
    stats.log_likelihood += (chunk_top + chunk_total.log()).sum();
    if (accumulate) {
      const Eigen::ArrayXd inverse_total = chunk_total.inverse();
      for (Eigen::Index k = 0; k < k_count; ++k) chunk.col(k) *= inverse_total;
      add_moments(x, first, chunk.matrix(), stats);
    }
  }
  return stats;
}

// M-step: weights, means, covariances (+ regularisation) from the statistics.
GaussianMixture maximisation(const SufficientStatistics& stats, Eigen::Index n,
                             const Eigen::VectorXd& regularisation) {
  const Eigen::Index d = stats.sum.rows();
  GaussianMixture mixture;
  for (Eigen::Index k = 0; k < stats.count.size(); ++k) {
    // scikit-learn's guard against an empty component.
    const double count = stats.count[k] + 10 * std::numeric_limits<double>::epsilon();
    GaussianComponent c;
    c.weight = count / static_cast<double>(n);
    c.mean = stats.sum.col(k) / count;
    const Eigen::MatrixXd& scatter = stats.scatter[static_cast<size_t>(k)];
    c.covariance.resize(d, d);
    for (Eigen::Index a = 0; a < d; ++a) {
      for (Eigen::Index b = 0; b <= a; ++b) {
        // sum r (x - mu)(x - mu)^T / count expanded, with mu = sum / count as scikit-learn has it.
        const double value =
            scatter(a, b) / count - c.mean[a] * c.mean[b] * (2 - stats.count[k] / count);
        c.covariance(a, b) = value;
        c.covariance(b, a) = value;
      }
      c.covariance(a, a) = std::max(c.covariance(a, a), 0.0) + regularisation[a];
    }
    mixture.components.push_back(std::move(c));
  }
  // Weights as scikit-learn normalises them.
  double total = 0;
  for (const GaussianComponent& c : mixture.components) total += c.weight;
  for (GaussianComponent& c : mixture.components) c.weight /= total;
  return mixture;
}

// ---- k-means++ initialisation --------------------------------------------------------------

// Weighted squared distances sum_j w_j (z_ij - c_j)^2 from every row of z to `centre`.
void squared_distances(const Eigen::MatrixXd& z, const Eigen::RowVectorXd& centre,
                       const Eigen::VectorXd& weights, Eigen::ArrayXd& out) {
  out.setZero(z.rows());
  for (Eigen::Index j = 0; j < z.cols(); ++j) {
    out += weights[j] * (z.col(j).array() - centre[j]).square();
  }
}

// k-means++ seeding (Arthur & Vassilvitskii 2007) and Lloyd iterations on z under the weighted
// distance; returns the centres.
Eigen::MatrixXd kmeans_plus_plus(const Eigen::MatrixXd& z, const Eigen::VectorXd& weights,
                                 int k_count, Random& random) {
  const Eigen::Index n = z.rows();
  Eigen::MatrixXd centres(k_count, z.cols());
  centres.row(0) = z.row(static_cast<Eigen::Index>(random.below(static_cast<std::uint64_t>(n))));
  Eigen::ArrayXd nearest, distance;
  squared_distances(z, centres.row(0), weights, nearest);
  for (int c = 1; c < k_count; ++c) {
    const double total = nearest.sum();
    Eigen::Index pick = static_cast<Eigen::Index>(random.below(static_cast<std::uint64_t>(n)));
    if (total > 0) {
      const double target = random.uniform() * total;
      double running = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        running += nearest[i];
        if (running > target) {
          pick = i;
          break;
        }
      }
    }
    centres.row(c) = z.row(pick);
    squared_distances(z, centres.row(c), weights, distance);
    nearest = nearest.min(distance);
  }

  std::vector<int> labels(static_cast<size_t>(n), -1);
  Eigen::ArrayXd best(n);
  for (int iteration = 0; iteration < kLloydIterations; ++iteration) {
    std::vector<int> next(static_cast<size_t>(n), 0);
    squared_distances(z, centres.row(0), weights, best);
    for (int c = 1; c < k_count; ++c) {
      squared_distances(z, centres.row(c), weights, distance);
      for (Eigen::Index i = 0; i < n; ++i) {
        if (distance[i] < best[i]) {
          best[i] = distance[i];
          next[static_cast<size_t>(i)] = c;
        }
      }
    }
    if (next == labels) break;
    labels = std::move(next);
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k_count, z.cols());
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(k_count);
    for (Eigen::Index i = 0; i < n; ++i) {
      sums.row(labels[static_cast<size_t>(i)]) += z.row(i);
      counts[labels[static_cast<size_t>(i)]] += 1;
    }
    for (int c = 0; c < k_count; ++c) {
      if (counts[c] > 0)
        centres.row(c) = sums.row(c) / counts[c];  // an empty cluster keeps its centre
    }
  }
  return centres;
}

// Hard responsibilities of x for the nearest centre, as M-step statistics.
SufficientStatistics statistics_of_nearest(const Eigen::MatrixXd& x, const Eigen::MatrixXd& centres,
                                           const Eigen::VectorXd& weights) {
  const auto k_count = centres.rows();
  SufficientStatistics stats(x.cols(), k_count);
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd r(kChunkRows, k_count);
  Eigen::ArrayXd best, distance;
  for (Eigen::Index first = 0; first < n; first += kChunkRows) {
    const Eigen::Index rows = std::min(kChunkRows, n - first);
    const Eigen::MatrixXd chunk = x.middleRows(first, rows);
    std::vector<Eigen::Index> label(static_cast<size_t>(rows), 0);
    squared_distances(chunk, centres.row(0), weights, best);
    for (Eigen::Index c = 1; c < k_count; ++c) {
      squared_distances(chunk, centres.row(c), weights, distance);
      for (Eigen::Index i = 0; i < rows; ++i) {
        if (distance[i] < best[i]) {
          best[i] = distance[i];
          label[static_cast<size_t>(i)] = c;
        }
      }
    }
    r.setZero();
    for (Eigen::Index i = 0; i < rows; ++i) r(i, label[static_cast<size_t>(i)]) = 1;
    add_moments(x, first, r.topRows(rows), stats);
  }
  return stats;
}

// Up to `count` distinct rows of x chosen at random (partial Fisher-Yates), or all of them.
Eigen::MatrixXd random_rows(const Eigen::MatrixXd& x, Eigen::Index count, Random& random) {
  const Eigen::Index n = x.rows();
  if (n <= count) return x;
  std::vector<Eigen::Index> order(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  Eigen::MatrixXd out(count, x.cols());
  for (Eigen::Index i = 0; i < count; ++i) {
    const auto j = i + static_cast<Eigen::Index>(random.below(static_cast<std::uint64_t>(n - i)));
    std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(j)]);
    out.row(i) = x.row(order[static_cast<size_t>(i)]);
  }
  return out;
}

struct EmRun {
  GaussianMixture mixture;
  double mean_log_likelihood = 0;
  int iterations = 0;
  bool converged = false;
};

// EM from `mixture` until the mean log-likelihood gains less than the tolerance. Each pass
// evaluates the likelihood of the current parameters and gathers the next M-step's statistics,
// so the final likelihood costs no extra pass.
EmRun run_em(const Eigen::MatrixXd& x, GaussianMixture mixture,
             const Eigen::VectorXd& regularisation, const MixtureFitOptions& options) {
  const auto n = static_cast<double>(x.rows());
  EmRun run{std::move(mixture), 0, 0, false};
  SufficientStatistics stats = expectation(x, prepare_kernels(run.mixture), true);
  double previous = stats.log_likelihood / n;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    run.mixture = maximisation(stats, x.rows(), regularisation);
    run.iterations = iteration;
    stats = expectation(x, prepare_kernels(run.mixture), iteration < options.max_iterations);
    const double current = stats.log_likelihood / n;
    const double gain = current - previous;
    previous = current;
    if (std::fabs(gain) < options.tolerance) {
      run.converged = true;
      break;
    }
  }
  run.mean_log_likelihood = previous;
  return run;
}

double bic_samples(const Eigen::MatrixXd& data, const MixtureFitOptions& options) {
  return options.effective_samples > 0 ? options.effective_samples
                                       : static_cast<double>(data.rows());
}

void require_samples(Eigen::Index n, int components) {
  const Eigen::Index needed = std::max<Eigen::Index>(2, components);
  if (n < needed) {
    throw InputError("", "fitting " + std::to_string(components) + " component(s) needs at least " +
                             std::to_string(needed) + " samples; got " + std::to_string(n));
  }
}

}  // namespace

double bic_score(double mean_log_likelihood, double samples, Eigen::Index dimension,
                 int components) {
  const auto d = static_cast<double>(dimension);
  const auto k = static_cast<double>(components);
  const double parameters = k * d * (d + 1) / 2 + k * d + k - 1;
  return -2 * samples * mean_log_likelihood + parameters * std::log(samples);
}

MixtureFit fit_gaussian(const Eigen::MatrixXd& data, const MixtureFitOptions& options) {
  require_samples(data.rows(), 1);
  const ActiveData prepared = prepare_data(data, options);
  const Eigen::Index d = prepared.centred.cols();
  const auto n = static_cast<double>(data.rows());

  // Exact ML covariance of the centred data (divisor n), summed in a fixed order.
  GaussianComponent active{1.0, Eigen::VectorXd::Zero(d), Eigen::MatrixXd(d, d)};
  for (Eigen::Index a = 0; a < d; ++a) {
    for (Eigen::Index b = 0; b <= a; ++b) {
      active.covariance(a, b) = active.covariance(b, a) =
          prepared.centred.col(a).dot(prepared.centred.col(b)) / n;
    }
  }
  MixtureFit fit;
  fit.mixture = embed(GaussianMixture{{active}}, prepared);
  fit.degenerate = prepared.degenerate;
  // At the ML estimate the mean log-likelihood is -(r log 2 pi + log pdet S + r) / 2.
  const PreparedGaussian gaussian(active.mean, active.covariance);
  const double log_normaliser = gaussian.log_density(active.mean);
  fit.mean_log_likelihood = log_normaliser - 0.5 * static_cast<double>(gaussian.rank());
  fit.bic = bic_score(fit.mean_log_likelihood, bic_samples(data, options), d, 1);
  return fit;
}

MixtureFit fit_gaussian_mixture(const Eigen::MatrixXd& data, int components,
                                const MixtureFitOptions& options) {
  SEEK_CHECK(components >= 1);
  if (components == 1) return fit_gaussian(data, options);
  require_samples(data.rows(), components);
  const ActiveData prepared = prepare_data(data, options);
  const Eigen::VectorXd regularisation = regularisation_for(prepared, options, data.cols());
  const Eigen::Index d = prepared.centred.cols();

  MixtureFit fit;
  fit.degenerate = prepared.degenerate;
  if (d == 0) {
    // Every coordinate is constant: a single point, however many components were asked for.
    return fit_gaussian(data, options);
  }
  // Restarts compete on a random subsample (all the data when it is small): k-means++ in
  // standardised units, then EM. The winner is refined by EM on all the data.
  Random random(options.seed);
  const Eigen::VectorXd weights = prepared.active_variance.cwiseInverse();
  const Eigen::MatrixXd sample = random_rows(prepared.centred, kInitialisationRows, random);
  EmRun best;
  for (int restart = 0; restart < std::max(1, options.restarts); ++restart) {
    const Eigen::MatrixXd centres = kmeans_plus_plus(sample, weights, components, random);
    GaussianMixture start = maximisation(statistics_of_nearest(sample, centres, weights),
                                         sample.rows(), regularisation);
    EmRun run = run_em(sample, std::move(start), regularisation, options);
    if (restart == 0 || run.mean_log_likelihood > best.mean_log_likelihood) best = std::move(run);
  }
  if (sample.rows() < prepared.centred.rows()) {
    best = run_em(prepared.centred, std::move(best.mixture), regularisation, options);
  }
  fit.mixture = std::move(best.mixture);
  fit.mean_log_likelihood = best.mean_log_likelihood;
  fit.iterations = best.iterations;
  fit.converged = best.converged;
  fit.mixture = embed(fit.mixture, prepared);
  fit.bic = bic_score(fit.mean_log_likelihood, bic_samples(data, options), d, components);
  return fit;
}

MixtureSelection select_gaussian_mixture(const Eigen::MatrixXd& data, int max_components,
                                         const MixtureFitOptions& options) {
  SEEK_CHECK(max_components >= 1);
  MixtureSelection selection;
  // Never more components than the data can support.
  const int limit = static_cast<int>(std::min<Eigen::Index>(max_components, data.rows() / 2));
  for (int k = 1; k <= std::max(1, limit); ++k) {
    MixtureFit fit = fit_gaussian_mixture(data, k, options);
    selection.bic.push_back(fit.bic);
    if (k == 1 || fit.bic < selection.best.bic) selection.best = std::move(fit);
  }
  return selection;
}

GaussianMixture em_step(const Eigen::MatrixXd& data, const GaussianMixture& start,
                        const Eigen::VectorXd& regularisation, double* mean_log_likelihood) {
  const SufficientStatistics stats = expectation(data, prepare_kernels(start), true);
  if (mean_log_likelihood)
    *mean_log_likelihood = stats.log_likelihood / static_cast<double>(data.rows());
  return maximisation(stats, data.rows(), regularisation);
}

}  // namespace seek::learn
