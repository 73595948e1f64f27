#include "services/planner/plan/continuation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "services/base/error.h"
#include "services/records/catch_map_file.h"

namespace seek::plan {
namespace {

bool is_translation(Channel c) { return c == Channel::kX || c == Channel::kY || c == Channel::kZ; }

// Index of `x` in the increasing `grid` for bilinear weights: the cell [i, i + 1] and the
// fraction along it.
std::pair<std::size_t, double> bracket(const std::vector<double>& grid, double x) {
  if (grid.size() == 1 || x <= grid.front()) return {0, 0.0};
  if (x >= grid.back()) return {grid.size() - 2, 1.0};
  const auto upper = std::upper_bound(grid.begin(), grid.end(), x);
  const auto i = static_cast<std::size_t>(upper - grid.begin()) - 1;
  return {i, (x - grid[i]) / (grid[i + 1] - grid[i])};
}

using BucketKey = std::array<long, 3>;

}  // namespace

DetectionModel::DetectionModel(std::vector<double> offsets, std::vector<double> speeds,
                               Eigen::MatrixXd probability)
    : offsets_(std::move(offsets)),
      speeds_(std::move(speeds)),
      probability_(std::move(probability)) {
  if (offsets_.empty() || speeds_.empty() ||
      probability_.rows() != static_cast<Eigen::Index>(speeds_.size()) ||
      probability_.cols() != static_cast<Eigen::Index>(offsets_.size())) {
    throw InputError("detection model", "needs a probability for every speed and offset");
  }
  if (!std::is_sorted(offsets_.begin(), offsets_.end()) ||
      std::adjacent_find(offsets_.begin(), offsets_.end()) != offsets_.end() ||
      !std::is_sorted(speeds_.begin(), speeds_.end()) ||
      std::adjacent_find(speeds_.begin(), speeds_.end()) != speeds_.end()) {
    throw InputError("detection model", "offsets and speeds must be strictly increasing");
  }
  if (!(probability_.array() >= 0).all() || !(probability_.array() <= 1).all())
    throw InputError("detection model", "probabilities must be in [0, 1]");
}

DetectionModel DetectionModel::from_catch_map(std::string_view csv, const std::string& source,
                                              double force, double stiffness, bool feed_forward) {
  const std::vector<records::CatchCell> cells = records::parse_catch_map(csv, source);
  // The measured force, cross stiffness and tool angle nearest the controller's (angle 0: the
  // peg's only one, the socket's aligned plug).
  double best_force = 0, best_stiffness = 0, best_angle = 0;
  double force_gap = 1e300, stiffness_gap = 1e300, angle_gap = 1e300;
  for (const records::CatchCell& c : cells) {
    if (std::abs(c.force_n - force) < force_gap)
      force_gap = std::abs(c.force_n - force), best_force = c.force_n;
    if (std::abs(c.stiffness_n_m - stiffness) < stiffness_gap)
      stiffness_gap = std::abs(c.stiffness_n_m - stiffness), best_stiffness = c.stiffness_n_m;
    if (std::abs(c.angle_deg) < angle_gap)
      angle_gap = std::abs(c.angle_deg), best_angle = c.angle_deg;
  }
  // Passes in every direction pooled: the model is a function of offset and speed (the
  // calibration sheet says how much the direction matters).
  std::map<double, std::map<double, std::pair<int, int>>> by_speed;  // speed -> offset -> counts
  for (const records::CatchCell& c : cells) {
    if (c.force_n != best_force || c.stiffness_n_m != best_stiffness || c.angle_deg != best_angle ||
        c.feed_forward != feed_forward)
      continue;
    auto& counts = by_speed[c.speed_mm_s * 1e-3][c.offset_mm * 1e-3];
    counts.first += c.caught;
    counts.second += c.passes;
  }
  if (by_speed.empty())
    throw InputError(source, "has no cells with feed_forward " +
                                 std::to_string(feed_forward ? 1 : 0) +
                                 "; measure them (seek-sim --catch-map)");
  std::vector<double> speeds, offsets;
  for (const auto& [offset, counts] : by_speed.begin()->second) offsets.push_back(offset);
  Eigen::MatrixXd probability(static_cast<Eigen::Index>(by_speed.size()),
                              static_cast<Eigen::Index>(offsets.size()));
  for (const auto& [speed, row] : by_speed) {
    const auto i = static_cast<Eigen::Index>(speeds.size());
    speeds.push_back(speed);
    Eigen::Index j = 0;
    for (const auto& [offset, counts] : row)
      probability(i, j++) = static_cast<double>(counts.first) / counts.second;
  }
  return DetectionModel(offsets, speeds, probability);
}

double DetectionModel::probability(double offset, double speed) const {
  if (offset >= offsets_.back()) return 0;
  const auto [i, s] = bracket(speeds_, speed);
  const auto [j, o] = bracket(offsets_, offset);
  const Eigen::Index i0 = static_cast<Eigen::Index>(i), j0 = static_cast<Eigen::Index>(j);
  const Eigen::Index i1 = std::min<Eigen::Index>(i0 + 1, probability_.rows() - 1);
  const Eigen::Index j1 = std::min<Eigen::Index>(j0 + 1, probability_.cols() - 1);
  const double low = (1 - o) * probability_(i0, j0) + o * probability_(i0, j1);
  const double high = (1 - o) * probability_(i1, j0) + o * probability_(i1, j1);
  return (1 - s) * low + s * high;
}

namespace {

// The coordinates with variance, which must be translations.
std::vector<Eigen::Index> moving_translations(const learn::Skill& skill,
                                              const Eigen::MatrixXd& covariance) {
  std::vector<Eigen::Index> moving;
  for (Eigen::Index j = 0; j < covariance.rows(); ++j) {
    if (covariance(j, j) <= 0) continue;
    if (!is_translation(skill.motion[static_cast<std::size_t>(j)])) {
      throw InputError("continuation",
                       "the Bayesian continuation needs a skill that moves only in x, y and z "
                       "(the catch map is a function of the lateral offset); this one moves in " +
                           std::string(channel_name(skill.motion[static_cast<std::size_t>(j)])));
    }
    moving.push_back(j);
  }
  if (moving.empty() || moving.size() > 3)
    throw InputError("continuation", "needs 1 to 3 moving coordinates");
  return moving;
}

// The grid over the prior's mean +- extent standard deviations, and its subsample points
// (cell by cell, the midpoint rule in each).
struct Quadrature {
  DensityGrid grid;
  std::vector<Eigen::Index> moving;
  Eigen::MatrixXd points;             // one per row, the skill's motion coordinates
  std::vector<Eigen::Index> cell_of;  // each point's grid cell
  double volume = 0;                  // each point's share of a cell's volume
};

Quadrature quadrature(const learn::Skill& skill, const learn::GaussianMixture& prior,
                      const PosteriorGridOptions& options) {
  const auto d = static_cast<Eigen::Index>(skill.motion.size());
  const Eigen::VectorXd mean = prior.mean();
  const Eigen::MatrixXd covariance = prior.covariance();
  Quadrature q;
  q.moving = moving_translations(skill, covariance);
  const auto m = static_cast<int>(q.moving.size());
  DensityGrid& grid = q.grid;
  grid.lower = grid.upper = Eigen::VectorXd::Zero(d);
  grid.cells.assign(static_cast<std::size_t>(d), 1);
  for (Eigen::Index j : q.moving) {
    const double half = options.extent * std::sqrt(covariance(j, j));
    grid.lower[j] = mean[j] - half;
    grid.upper[j] = mean[j] + half;
    grid.cells[static_cast<std::size_t>(j)] = options.cells;
  }
  for (Eigen::Index j = 0; j < d; ++j) {
    if (grid.cells[static_cast<std::size_t>(j)] == 1) grid.lower[j] = grid.upper[j] = mean[j];
  }
  const int sub = std::max(1, options.subsamples);
  const auto subpoints = static_cast<int>(std::pow(sub, m));
  const Eigen::Index cells = grid.size();
  q.points.resize(cells * subpoints, d);
  q.cell_of.resize(static_cast<std::size_t>(cells * subpoints));
  q.volume = 1.0 / subpoints;
  for (Eigen::Index j : q.moving) q.volume *= grid.cell_width(j);
  for (Eigen::Index c = 0, row = 0; c < cells; ++c) {
    const Eigen::VectorXd centre = grid.centre(c);
    for (int s = 0; s < subpoints; ++s, ++row) {
      Eigen::VectorXd x = centre;
      for (int i = 0, rest = s; i < m; ++i, rest /= sub) {
        const Eigen::Index j = q.moving[static_cast<std::size_t>(i)];
        x[j] += ((rest % sub + 0.5) / sub - 0.5) * grid.cell_width(j);
      }
      q.points.row(row) = x.transpose();
      q.cell_of[static_cast<std::size_t>(row)] = c;
    }
  }
  return q;
}

}  // namespace

struct NonDetectionLikelihood::Index {
  struct Segment {
    Eigen::Vector3d a, b;
    double speed;
    int path;
  };
  std::vector<Eigen::Index> moving;
  DetectionModel detection;
  std::vector<Segment> segments;
  std::map<BucketKey, std::vector<int>> buckets;

  Eigen::Vector3d point3(const Eigen::VectorXd& x) const {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < moving.size(); ++i) p[static_cast<Eigen::Index>(i)] = x[moving[i]];
    return p;
  }
  BucketKey key_of(const Eigen::Vector3d& p) const {
    BucketKey k{0, 0, 0};
    for (std::size_t i = 0; i < moving.size(); ++i)
      k[i] = std::lround(std::floor(p[static_cast<Eigen::Index>(i)] / detection.reach()));
    return k;
  }
};

NonDetectionLikelihood::NonDetectionLikelihood(std::vector<Eigen::Index> moving,
                                               Eigen::Index dimension,
                                               const std::vector<TravelledPath>& travelled,
                                               const DetectionModel& detection,
                                               const std::string& at)
    : index_(std::make_unique<Index>(Index{std::move(moving), detection, {}, {}})) {
  for (std::size_t n = 0; n < travelled.size(); ++n) {
    if (travelled[n].pose.cols() != dimension || travelled[n].t.size() != travelled[n].pose.rows())
      throw InputError(at + "[" + std::to_string(n) + "]", "needs a time and a pose per waypoint");
  }
  Index& ix = *index_;
  const double reach = detection.reach();
  for (std::size_t n = 0; n < travelled.size() && reach > 0; ++n) {
    const TravelledPath& path = travelled[n];
    for (Eigen::Index r = 0; r + 1 < path.pose.rows(); ++r) {
      Index::Segment s{ix.point3(path.pose.row(r).transpose()),
                       ix.point3(path.pose.row(r + 1).transpose()), 0, static_cast<int>(n)};
      const double dt = path.t[r + 1] - path.t[r];
      s.speed = dt > 0 ? (s.b - s.a).norm() / dt : 0;
      const auto index = static_cast<int>(ix.segments.size());
      ix.segments.push_back(s);
      const Eigen::Vector3d low = s.a.cwiseMin(s.b).array() - reach;
      const Eigen::Vector3d high = s.a.cwiseMax(s.b).array() + reach;
      const BucketKey k0 = ix.key_of(low), k1 = ix.key_of(high);
      for (long x = k0[0]; x <= k1[0]; ++x)
        for (long y = k0[1]; y <= k1[1]; ++y)
          for (long z = k0[2]; z <= k1[2]; ++z) ix.buckets[{x, y, z}].push_back(index);
    }
  }
}

NonDetectionLikelihood::~NonDetectionLikelihood() = default;
NonDetectionLikelihood::NonDetectionLikelihood(NonDetectionLikelihood&&) noexcept = default;

// A pass is a run of consecutive segments of one path within reach.
double NonDetectionLikelihood::operator()(const Eigen::VectorXd& point) const {
  const Index& ix = *index_;
  const Eigen::Vector3d x = ix.point3(point);
  if (!(ix.detection.reach() > 0)) return 1.0;
  const auto found = ix.buckets.find(ix.key_of(x));
  if (found == ix.buckets.end()) return 1.0;
  const double reach = ix.detection.reach();
  double l = 1;
  int previous = -2;
  double closest = 1e300, speed = 0;
  auto close_pass = [&] {
    if (closest < reach) l *= 1 - ix.detection.probability(closest, speed);
    closest = 1e300;
  };
  for (int index : found->second) {
    const Index::Segment& s = ix.segments[static_cast<std::size_t>(index)];
    const Eigen::Vector3d ab = s.b - s.a;
    const double length2 = ab.squaredNorm();
    const double u = length2 > 0 ? std::clamp((x - s.a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    const double distance = (s.a + u * ab - x).norm();
    if (distance >= reach) continue;
    const bool same_pass =
        index == previous + 1 && ix.segments[static_cast<std::size_t>(previous)].path == s.path;
    if (!same_pass) close_pass();
    if (distance < closest) closest = distance, speed = s.speed;
    previous = index;
  }
  close_pass();
  return l;
}

Posterior non_detection_posterior(const learn::Skill& skill, const learn::GaussianMixture& prior,
                                  const std::vector<TravelledPath>& travelled,
                                  const DetectionModel& detection,
                                  const PosteriorGridOptions& options) {
  const auto dimension = static_cast<Eigen::Index>(skill.motion.size());
  Quadrature q = quadrature(skill, prior, options);
  const NonDetectionLikelihood likelihood(q.moving, dimension, travelled, detection);
  const learn::MixtureDensity density(prior);
  DensityGrid& grid = q.grid;
  grid.mass = Eigen::VectorXd::Zero(grid.size());
  double prior_total = 0;
  for (Eigen::Index g = 0; g < q.points.rows(); ++g) {
    const Eigen::VectorXd x = q.points.row(g).transpose();
    const double p = std::exp(density.log_density(x));
    prior_total += p;
    grid.mass[q.cell_of[static_cast<std::size_t>(g)]] += p * likelihood(x);
  }
  const double total = grid.mass.sum();
  if (!(total > 0)) throw InputError("continuation", "the posterior has no mass on its grid");
  grid.mass /= total;
  return {std::move(grid), 1 - total / prior_total};
}

learn::MissEvidence miss_evidence(const learn::Skill& skill, const learn::GaussianMixture& prior,
                                  const std::vector<std::vector<TravelledPath>>& misses,
                                  const std::vector<int>& found_before,
                                  const DetectionModel& detection,
                                  const PosteriorGridOptions& options) {
  if (found_before.size() != misses.size())
    throw InputError("misses", "need the found positions before each");
  learn::MissEvidence out;
  if (misses.empty()) return out;
  const Quadrature q = quadrature(skill, prior, options);
  out.points = q.points;
  out.volume = Eigen::VectorXd::Constant(q.points.rows(), q.volume);
  const auto dimension = static_cast<Eigen::Index>(skill.motion.size());
  for (std::size_t j = 0; j < misses.size(); ++j) {
    const NonDetectionLikelihood likelihood(q.moving, dimension, misses[j], detection,
                                            "misses[" + std::to_string(j) + "].travelled");
    learn::MissEvidence::Miss miss;
    miss.found_before = found_before[j];
    for (Eigen::Index g = 0; g < q.points.rows(); ++g) {
      const double l = likelihood(q.points.row(g).transpose());
      if (l < 1) miss.below_one.emplace_back(g, l);
    }
    out.misses.push_back(std::move(miss));
  }
  return out;
}

}  // namespace seek::plan
