#include "services/planner/plan/ergodic_metric.h"

#include <cmath>
#include <numbers>

#include "services/base/error.h"

namespace seek::plan {

int moving_dimension(const learn::GaussianMixture& distribution) {
  const Eigen::MatrixXd covariance = distribution.covariance();
  int count = 0;
  for (Eigen::Index i = 0; i < covariance.rows(); ++i) count += covariance(i, i) > 0 ? 1 : 0;
  return count;
}

int default_coefficients_per_dimension(int dimension) {
  switch (dimension) {
    case 1:
      return 20;
    case 2:
      return 10;
    case 3:
      return 8;
    case 4:
      return 6;
    default:
      return 5;
  }
}

ErgodicBasis::ErgodicBasis(const learn::GaussianMixture& distribution,
                           int coefficients_per_dimension, double margin_std,
                           const Eigen::MatrixXd& must_contain)
    : per_dimension_(coefficients_per_dimension) {
  SEEK_CHECK(per_dimension_ >= 1 && margin_std > 0);
  const Eigen::VectorXd mean = distribution.mean();
  const Eigen::MatrixXd covariance = distribution.covariance();
  for (Eigen::Index i = 0; i < mean.size(); ++i) {
    if (covariance(i, i) > 0) coordinates_.push_back(i);
  }
  const int d = dimension();
  lower_.resize(d);
  width_.resize(d);
  for (int a = 0; a < d; ++a) {
    const Eigen::Index i = coordinates_[static_cast<size_t>(a)];
    const double spread = margin_std * std::sqrt(covariance(i, i));
    double low = mean[i] - spread, high = mean[i] + spread;
    for (Eigen::Index r = 0; r < must_contain.rows(); ++r) {
      low = std::min(low, must_contain(r, i));
      high = std::max(high, must_contain(r, i));
    }
    lower_[a] = low;
    width_[a] = high - low;
  }

  // Lambda_k and 1/h_k for every multi-index, the first coordinate varying fastest.
  Eigen::Index count = 1;
  for (int a = 0; a < d; ++a) count *= per_dimension_;
  weights_.resize(count);
  inverse_norm_.resize(count);
  for (Eigen::Index index = 0; index < count; ++index) {
    double squared = 0, inverse = 1;
    for (int a = 0; a < d; ++a) {
      const int k = frequency(index, a);
      squared += static_cast<double>(k) * k;
      if (k > 0) inverse *= std::numbers::sqrt2;  // h = prod sqrt(1/2) over non-zero k
    }
    weights_[index] = std::pow(1 + squared, -0.5 * (d + 1));
    inverse_norm_[index] = inverse;
  }
}

int ErgodicBasis::frequency(Eigen::Index index, int i) const {
  for (int a = 0; a < i; ++a) index /= per_dimension_;
  return static_cast<int>(index % per_dimension_);
}

Eigen::VectorXd ErgodicBasis::normalise(const Eigen::VectorXd& x) const {
  Eigen::VectorXd u(dimension());
  for (int a = 0; a < dimension(); ++a) {
    u[a] = std::clamp((x[coordinates_[static_cast<size_t>(a)]] - lower_[a]) / width_[a], 0.0, 1.0);
  }
  return u;
}

void ErgodicBasis::cosines(const Eigen::VectorXd& u, Eigen::MatrixXd& cos_table,
                           Eigen::MatrixXd* sin_table) const {
  cos_table.resize(per_dimension_, dimension());
  if (sin_table) sin_table->resize(per_dimension_, dimension());
  for (int a = 0; a < dimension(); ++a) {
    const double theta = std::numbers::pi * u[a];
    const double c1 = std::cos(theta), s1 = std::sin(theta);
    // cos(k theta), sin(k theta) by the angle-addition recurrence.
    double c = 1, s = 0;
    for (int k = 0; k < per_dimension_; ++k) {
      cos_table(k, a) = c;
      if (sin_table) (*sin_table)(k, a) = s;
      const double next_c = c * c1 - s * s1;
      s = s * c1 + c * s1;
      c = next_c;
    }
  }
}

void ErgodicBasis::evaluate(const Eigen::VectorXd& u, Eigen::VectorXd& values) const {
  Eigen::MatrixXd table;
  cosines(u, table, nullptr);
  values.resize(count());
  // Products over dimensions, built up one dimension at a time.
  values[0] = 1;
  Eigen::Index filled = 1;
  for (int a = 0; a < dimension(); ++a) {
    for (int k = per_dimension_ - 1; k >= 0; --k) {
      for (Eigen::Index j = 0; j < filled; ++j) values[k * filled + j] = values[j] * table(k, a);
    }
    filled *= per_dimension_;
  }
  values.array() *= inverse_norm_.array();
}

void ErgodicBasis::evaluate_with_gradient(const Eigen::VectorXd& u, Eigen::VectorXd& values,
                                          Eigen::MatrixXd& gradient) const {
  Eigen::MatrixXd cos_table, sin_table;
  cosines(u, cos_table, &sin_table);
  const int d = dimension();
  values.resize(count());
  gradient.resize(count(), d);
  for (Eigen::Index index = 0; index < count(); ++index) {
    double product = 1;
    Eigen::Index rest = index;
    int k[16];
    for (int a = 0; a < d; ++a) {
      k[a] = static_cast<int>(rest % per_dimension_);
      rest /= per_dimension_;
      product *= cos_table(k[a], a);
    }
    values[index] = product * inverse_norm_[index];
    for (int a = 0; a < d; ++a) {
      // d/du_a cos(k pi u_a) = -k pi sin(k pi u_a); the other factors unchanged.
      double others = inverse_norm_[index];
      for (int b = 0; b < d; ++b) {
        if (b != a) others *= cos_table(k[b], b);
      }
      gradient(index, a) = -k[a] * std::numbers::pi * sin_table(k[a], a) * others;
    }
  }
}

Eigen::VectorXd ErgodicBasis::weighted_gradient(const Eigen::VectorXd& weights,
                                                const Eigen::VectorXd& u) const {
  Eigen::MatrixXd cos_table, sin_table;
  cosines(u, cos_table, &sin_table);
  const int d = dimension();
  const Eigen::VectorXd scaled = weights.cwiseProduct(inverse_norm_);
  Eigen::VectorXd gradient(d);
  Eigen::VectorXd current, next;
  for (int a = 0; a < d; ++a) {
    // Contract dimension 0, then 1, ...: each pass sums the fastest index against its vector,
    // cos(k pi u_b) for b != a and d/du_a cos(k pi u_a) = -k pi sin(k pi u_a) for b == a.
    current = scaled;
    for (int b = 0; b < d; ++b) {
      const Eigen::Index rest = current.size() / per_dimension_;
      next.setZero(rest);
      for (Eigen::Index j = 0; j < rest; ++j) {
        double sum = 0;
        for (int k = 0; k < per_dimension_; ++k) {
          const double factor = b == a ? -k * std::numbers::pi * sin_table(k, b) : cos_table(k, b);
          sum += current[j * per_dimension_ + k] * factor;
        }
        next[j] = sum;
      }
      current.swap(next);
    }
    gradient[a] = current[0];
  }
  return gradient;
}

Eigen::VectorXd ErgodicBasis::distribution_coefficients(
    const learn::GaussianMixture& distribution) const {
  const int d = dimension();
  SEEK_CHECK(d <= 16);
  // Each component in box coordinates.
  struct Normalised {
    double weight;
    Eigen::VectorXd mean;
    Eigen::MatrixXd covariance;
  };
  std::vector<Normalised> components;
  for (const learn::GaussianComponent& c : distribution.components) {
    Normalised n{c.weight, Eigen::VectorXd(d), Eigen::MatrixXd(d, d)};
    for (int a = 0; a < d; ++a) {
      const Eigen::Index i = coordinates_[static_cast<size_t>(a)];
      n.mean[a] = (c.mean[i] - lower_[a]) / width_[a];
      for (int b = 0; b < d; ++b) {
        n.covariance(a, b) =
            c.covariance(i, coordinates_[static_cast<size_t>(b)]) / (width_[a] * width_[b]);
      }
    }
    components.push_back(std::move(n));
  }

  Eigen::VectorXd phi(count());
  Eigen::VectorXd w(d);
  const int sign_patterns = d > 0 ? 1 << (d - 1) : 1;
  for (Eigen::Index index = 0; index < count(); ++index) {
    double sum = 0;
    for (int pattern = 0; pattern < sign_patterns; ++pattern) {
      for (int a = 0; a < d; ++a) {
        const double sign = a == 0 ? 1.0 : ((pattern >> (a - 1)) & 1 ? -1.0 : 1.0);
        w[a] = sign * std::numbers::pi * frequency(index, a);
      }
      for (const Normalised& c : components) {
        sum += c.weight * std::cos(w.dot(c.mean)) * std::exp(-0.5 * w.dot(c.covariance * w));
      }
    }
    phi[index] = sum / sign_patterns * inverse_norm_[index];
  }
  return phi;
}

Eigen::VectorXd ErgodicBasis::trajectory_coefficients(const Eigen::MatrixXd& points,
                                                      const Eigen::VectorXd& time_weights) const {
  SEEK_CHECK(points.rows() > 0);
  SEEK_CHECK(time_weights.size() == 0 || time_weights.size() == points.rows());
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(count());
  Eigen::VectorXd values;
  double total = 0;
  for (Eigen::Index r = 0; r < points.rows(); ++r) {
    evaluate(normalise(points.row(r).transpose()), values);
    const double weight = time_weights.size() ? time_weights[r] : 1.0;
    sum += weight * values;
    total += weight;
  }
  SEEK_CHECK(total > 0);
  return sum / total;
}

double ErgodicBasis::metric(const Eigen::VectorXd& trajectory,
                            const Eigen::VectorXd& distribution) const {
  return (weights_.array() * (trajectory - distribution).array().square()).sum();
}

Eigen::VectorXd trapezoid_time_weights(const Eigen::VectorXd& t) {
  const Eigen::Index n = t.size();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  if (n == 1) {
    w[0] = 1;
    return w;
  }
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double half = 0.5 * (t[i + 1] - t[i]);
    w[i] += half;
    w[i + 1] += half;
  }
  return w;
}

double ergodic_metric(const learn::GaussianMixture& distribution, const Eigen::VectorXd& t,
                      const Eigen::MatrixXd& points, int coefficients_per_dimension,
                      Eigen::Index max_samples) {
  SEEK_CHECK(t.size() == points.rows() && t.size() > 0);
  const int active = moving_dimension(distribution);
  if (active == 0) return 0;
  const int k = coefficients_per_dimension > 0 ? coefficients_per_dimension
                                               : default_coefficients_per_dimension(active);
  const ErgodicBasis basis(distribution, k, 4.0, points.topRows(1));

  // Time-uniform resampling when there are more samples than the basis can tell apart.
  Eigen::MatrixXd samples = points;
  Eigen::VectorXd weights = trapezoid_time_weights(t);
  if (points.rows() > max_samples && t[t.size() - 1] > t[0]) {
    samples.resize(max_samples, points.cols());
    const double duration = t[t.size() - 1] - t[0];
    Eigen::Index segment = 0;
    for (Eigen::Index r = 0; r < max_samples; ++r) {
      const double at =
          t[0] + duration * (static_cast<double>(r) + 0.5) / static_cast<double>(max_samples);
      while (segment + 2 < t.size() && t[segment + 1] < at) ++segment;
      const double alpha = std::clamp((at - t[segment]) / (t[segment + 1] - t[segment]), 0.0, 1.0);
      samples.row(r) = (1 - alpha) * points.row(segment) + alpha * points.row(segment + 1);
    }
    weights = Eigen::VectorXd();
  }
  return basis.metric(basis.trajectory_coefficients(samples, weights),
                      basis.distribution_coefficients(distribution));
}

}  // namespace seek::plan
