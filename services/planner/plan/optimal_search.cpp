#include "services/planner/plan/optimal_search.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <numbers>

#include "services/base/error.h"
#include "services/base/random.h"
#include "services/planner/plan/sampling.h"

namespace seek::plan {

OptimalSearchBound OptimalSearchBound::of_mixture(const learn::GaussianMixture& mixture,
                                                  std::uint64_t seed, int samples) {
  if (mixture.dimension() < 2)
    throw InputError("distribution", "the bound of optimal search needs x and y");
  const learn::GaussianMixture plane = mixture.marginal(0, 2);
  OptimalSearchBound bound;
  if (plane.components.size() == 1) {
    const double determinant = plane.components[0].covariance.determinant();
    if (!(determinant > 0))
      throw InputError("distribution", "is degenerate in the plane: it has no area to search");
    bound.kind_ = Kind::kGaussian;
    bound.scale_ = 2 * std::numbers::pi * std::sqrt(determinant);
    return bound;
  }
  Random random(seed);
  const Eigen::MatrixXd draws = sample_mixture(plane, samples, random);
  const learn::MixtureDensity density(plane);
  std::vector<double> p(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i)
    p[static_cast<std::size_t>(i)] = std::exp(density.log_density(draws.row(i).transpose()));
  std::sort(p.begin(), p.end(), std::greater<>());
  bound.kind_ = Kind::kRegions;
  bound.area_.resize(p.size());
  double area = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    area += 1.0 / (p[i] * samples);
    bound.area_[i] = area;
  }
  return bound;
}

OptimalSearchBound OptimalSearchBound::of_disc(double radius) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw InputError("radius", "must be positive and finite");
  OptimalSearchBound bound;
  bound.kind_ = Kind::kDisc;
  bound.scale_ = std::numbers::pi * radius * radius;
  return bound;
}

double OptimalSearchBound::mass_within(double area) const {
  if (!(area > 0)) return 0;
  switch (kind_) {
    case Kind::kGaussian:
      return 1 - std::exp(-area / scale_);
    case Kind::kDisc:
      return std::min(1.0, area / scale_);
    case Kind::kRegions: {
      const auto k = std::upper_bound(area_.begin(), area_.end(), area) - area_.begin();
      return static_cast<double>(k) / static_cast<double>(area_.size());
    }
  }
  return 0;
}

DetectionForecast forecast_detection(const learn::GaussianMixture& distribution,
                                     const std::array<Eigen::Index, 2>& plane,
                                     const Eigen::VectorXd& t, const Eigen::MatrixXd& pose,
                                     double sweep_width, int times, int samples,
                                     std::uint64_t seed) {
  DetectionForecast forecast;
  if (t.size() == 0) return forecast;
  // The path's waypoints in the plane, kept an eighth of the sweep width apart at most (a
  // pass's distance is then off by a sixteenth of W at worst).
  std::vector<Eigen::Vector2d> kept;
  std::vector<double> kept_time;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const Eigen::Vector2d p(pose(i, plane[0]), pose(i, plane[1]));
    if (kept.empty() || (p - kept.back()).norm() >= sweep_width / 8 || i + 1 == t.size()) {
      kept.push_back(p);
      kept_time.push_back(t[i]);
    }
  }
  Eigen::MatrixXd points(static_cast<Eigen::Index>(kept.size()), 2);
  for (std::size_t i = 0; i < kept.size(); ++i)
    points.row(static_cast<Eigen::Index>(i)) = kept[i].transpose();
  using Tree = nanoflann::KDTreeEigenMatrixAdaptor<Eigen::MatrixXd, 2, nanoflann::metric_L2_Simple>;
  const Tree tree(2, std::cref(points), 10);

  learn::GaussianMixture marginal;
  for (const learn::GaussianComponent& c : distribution.components) {
    learn::GaussianComponent m;
    m.weight = c.weight;
    m.mean = Eigen::Vector2d(c.mean[plane[0]], c.mean[plane[1]]);
    m.covariance.resize(2, 2);
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) m.covariance(a, b) = c.covariance(plane[a], plane[b]);
    marginal.components.push_back(std::move(m));
  }
  Random random(seed);
  const Eigen::MatrixXd holes = sample_mixture(marginal, samples, random);
  std::vector<double> first_pass(static_cast<std::size_t>(samples),
                                 std::numeric_limits<double>::infinity());
  std::vector<std::pair<Eigen::Index, double>> matches;
  const double radius_squared = 0.25 * sweep_width * sweep_width;
  for (int k = 0; k < samples; ++k) {
    const Eigen::Vector2d hole = holes.row(k).transpose();
    matches.clear();
    tree.index->radiusSearch(hole.data(), radius_squared, matches, nanoflann::SearchParams());
    for (const auto& [index, distance] : matches)
      first_pass[static_cast<std::size_t>(k)] = std::min(
          first_pass[static_cast<std::size_t>(k)], kept_time[static_cast<std::size_t>(index)]);
  }
  std::sort(first_pass.begin(), first_pass.end());
  const double end = t[t.size() - 1];
  forecast.time = Eigen::VectorXd::LinSpaced(times, 0, end);
  forecast.found.resize(times);
  for (int i = 0; i < times; ++i) {
    const auto found = std::upper_bound(first_pass.begin(), first_pass.end(), forecast.time[i]) -
                       first_pass.begin();
    forecast.found[i] = static_cast<double>(found) / samples;
  }
  forecast.covered_mass = forecast.found[times - 1];
  return forecast;
}

}  // namespace seek::plan
