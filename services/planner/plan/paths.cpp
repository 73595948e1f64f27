#include "services/planner/plan/paths.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "services/base/error.h"
#include "services/planner/plan/itinerary.h"
#include "services/planner/plan/sampling.h"
#include "services/planner/plan/savitzky_golay.h"
#include "services/planner/plan/time_parameterisation.h"

namespace seek::plan {
namespace {

// Seeds for the different random streams of one plan, so that adding draws to one stream
// never shifts another.
constexpr std::uint64_t kSamplingStream = 0x5345454b53414d50ull;  // "SEEKSAMP"
constexpr std::uint64_t kSolverStream = 0x5345454b534f4c56ull;    // "SEEKSOLV"
constexpr std::uint64_t kWalkStream = 0x5345454b57414c4bull;      // "SEEKWALK"

// Blend the offset between the smoothed start and the true start out over `span` points.
void pin_start(Eigen::MatrixXd& path, const Eigen::VectorXd& start, int span) {
  const Eigen::RowVectorXd offset = path.row(0) - start.transpose();
  const Eigen::Index n = std::min<Eigen::Index>(span, path.rows());
  for (Eigen::Index i = 0; i < n; ++i) {
    const double weight =
        0.5 * (1 + std::cos(std::numbers::pi * static_cast<double>(i) / static_cast<double>(n)));
    path.row(i) -= weight * offset;
  }
  path.row(0) = start.transpose();
}

std::vector<Eigen::Index> moving_coordinates(const learn::Skill& skill) {
  std::vector<Eigen::Index> moving;
  const Eigen::MatrixXd covariance = skill.exploration.mixture.covariance();
  for (Eigen::Index i = 0; i < covariance.rows(); ++i) {
    if (covariance(i, i) > 0) moving.push_back(i);
  }
  return moving;
}

}  // namespace

GeometricPath tshix_path(const learn::Skill& skill, const TshixOptions& options,
                         const Eigen::VectorXd& start, std::uint64_t seed,
                         const CancellationCheck& cancelled) {
  const Eigen::VectorXd scales = skill.length_scales();
  GeometricPath out;

  Random sampling_random(seed ^ kSamplingStream);
  out.points = sample_mixture(sampling_distribution(skill.exploration.mixture, options.sampling),
                              options.samples, sampling_random);

  ItineraryOptions solver;
  solver.kicks = options.solver_kicks > 0 ? options.solver_kicks : default_kicks(options.samples);
  solver.seed = seed ^ kSolverStream;
  const Eigen::MatrixXd scaled = out.points * scales.asDiagonal();
  const Itinerary itinerary =
      shortest_open_itinerary(scaled, start.cwiseProduct(scales), solver, cancelled);
  out.order = itinerary.order;
  out.itinerary_length = itinerary.length;

  Eigen::MatrixXd path(out.points.rows() + 1, out.points.cols());
  path.row(0) = start.transpose();
  for (size_t i = 0; i < itinerary.order.size(); ++i) {
    path.row(static_cast<Eigen::Index>(i) + 1) = out.points.row(itinerary.order[i]);
  }
  if (options.resample_by_arc_length) path = resample_by_arc_length(path, scales, path.rows());
  if (options.smoothing_window > 1) {
    path = savitzky_golay(path, options.smoothing_window, options.smoothing_order,
                          options.smoothing_edge);
    pin_start(path, start, options.smoothing_window);
  }
  out.path = std::move(path);
  return out;
}

std::array<Eigen::Index, 2> search_plane(const learn::Skill& skill, const std::string& planner) {
  std::vector<Eigen::Index> plane;
  for (Eigen::Index i : moving_coordinates(skill)) {
    if (!is_rotation(skill.motion[static_cast<size_t>(i)])) plane.push_back(i);
  }
  if (plane.size() < 2) {
    throw InputError(planner,
                     "needs two translation coordinates that the demonstrator moved; "
                     "this skill has " +
                         std::to_string(plane.size()));
  }
  return {plane[0], plane[1]};
}

GeometricPath spiral_path(const learn::Skill& skill, const SpiralOptions& options,
                          const Eigen::VectorXd& start) {
  const std::array<Eigen::Index, 2> plane = search_plane(skill, "spiral");
  const Eigen::MatrixXd covariance = skill.exploration.mixture.covariance();
  const double sigma_a = std::sqrt(covariance(plane[0], plane[0]));
  const double sigma_b = std::sqrt(covariance(plane[1], plane[1]));
  const double pitch = options.pitch > 0 ? options.pitch : 0.25 * std::min(sigma_a, sigma_b);
  const double radius =
      options.max_radius > 0 ? options.max_radius : 2.5 * std::max(sigma_a, sigma_b);
  if (!(pitch < radius)) {
    throw InputError("spiral.pitch", "the pitch must be smaller than the maximum radius");
  }

  // r = pitch * theta / (2 pi), vertices every ~pitch/16 of arc.
  const double turns = radius / pitch;
  const double step = pitch / 16;
  std::vector<Eigen::VectorXd> vertices{start};
  double theta = 0;
  const double theta_end = 2 * std::numbers::pi * turns;
  while (theta < theta_end) {
    const double r = pitch * theta / (2 * std::numbers::pi);
    theta = std::min(theta_end, theta + std::min(0.2, step / std::max(r, step)));
    const double r_next = pitch * theta / (2 * std::numbers::pi);
    Eigen::VectorXd p = start;
    p[plane[0]] += r_next * std::cos(theta);
    p[plane[1]] += r_next * std::sin(theta);
    vertices.push_back(std::move(p));
  }
  GeometricPath out;
  out.path.resize(static_cast<Eigen::Index>(vertices.size()), start.size());
  for (size_t i = 0; i < vertices.size(); ++i)
    out.path.row(static_cast<Eigen::Index>(i)) = vertices[i].transpose();
  return out;
}

GeometricPath random_walk_path(const learn::Skill& skill, const RandomWalkOptions& options,
                               const Eigen::VectorXd& start, std::uint64_t seed,
                               const CancellationCheck& cancelled) {
  const std::vector<Eigen::Index> moving = moving_coordinates(skill);
  const auto d = static_cast<Eigen::Index>(moving.size());
  if (d == 0) throw InputError("random_walk", "the skill has no coordinate the demonstrator moved");
  const Eigen::VectorXd scales = skill.length_scales();

  // The walk lives in the scaled moving coordinates.
  const Eigen::VectorXd mean_full = skill.exploration.mixture.mean();
  const Eigen::MatrixXd covariance_full = skill.exploration.mixture.covariance();
  Eigen::VectorXd mean(d);
  Eigen::MatrixXd covariance(d, d);
  for (Eigen::Index a = 0; a < d; ++a) {
    mean[a] = mean_full[moving[static_cast<size_t>(a)]] * scales[moving[static_cast<size_t>(a)]];
    for (Eigen::Index b = 0; b < d; ++b) {
      covariance(a, b) =
          covariance_full(moving[static_cast<size_t>(a)], moving[static_cast<size_t>(b)]) *
          scales[moving[static_cast<size_t>(a)]] * scales[moving[static_cast<size_t>(b)]];
    }
  }
  const learn::PreparedGaussian region(mean, covariance);

  const double step =
      options.step_length > 0 ? options.step_length : 0.1 * skill.timing.moving_speed_median;
  if (!(step > 0))
    throw InputError("random_walk.step_length",
                     "the skill has no speed statistics; give a step length");
  const double length = options.length > 0 ? options.length
                                           : reference_tshix_length(skill, options.match_samples,
                                                                    start, seed, cancelled);
  const auto steps = static_cast<Eigen::Index>(std::ceil(length / step));
  if (steps > 2000000) throw LimitError("random_walk.length", "would take more than 2000000 steps");

  Random random(seed ^ kWalkStream);
  Eigen::VectorXd position(d), heading(d);
  for (Eigen::Index a = 0; a < d; ++a)
    position[a] = start[moving[static_cast<size_t>(a)]] * scales[moving[static_cast<size_t>(a)]];
  for (Eigen::Index a = 0; a < d; ++a) heading[a] = random.normal();
  heading.normalize();

  GeometricPath out;
  out.path.resize(steps + 1, start.size());
  out.path.row(0) = start.transpose();
  Eigen::VectorXd noise(d);
  for (Eigen::Index s = 1; s <= steps; ++s) {
    for (Eigen::Index a = 0; a < d; ++a) noise[a] = random.normal();
    heading = (heading + options.turn_std * noise).normalized();
    // Outside the 3-sigma region: turn back towards the mean.
    if (options.confined && region.mahalanobis_squared(position + step * heading) > 9.0) {
      heading = ((mean - position).normalized() + 0.3 * noise).normalized();
    }
    position += step * heading;
    Eigen::RowVectorXd row = start.transpose();
    for (Eigen::Index a = 0; a < d; ++a) {
      row[moving[static_cast<size_t>(a)]] = position[a] / scales[moving[static_cast<size_t>(a)]];
    }
    out.path.row(s) = row;
  }
  return out;
}

double reference_tshix_length(const learn::Skill& skill, int samples, const Eigen::VectorXd& start,
                              std::uint64_t seed, const CancellationCheck& cancelled) {
  TshixOptions options;
  options.samples = samples;
  const GeometricPath path = tshix_path(skill, options, start, seed, cancelled);
  return polyline_length(path.path, skill.length_scales());
}

PlaneEllipse plane_ellipse(const learn::Skill& skill, const std::string& planner) {
  const std::array<Eigen::Index, 2> plane = search_plane(skill, planner);
  const Eigen::VectorXd mean = skill.exploration.mixture.mean();
  const Eigen::MatrixXd covariance = skill.exploration.mixture.covariance();
  Eigen::Matrix2d block;
  block << covariance(plane[0], plane[0]), covariance(plane[0], plane[1]),
      covariance(plane[1], plane[0]), covariance(plane[1], plane[1]);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(block);
  PlaneEllipse e;
  e.plane = plane;
  e.mean = mean;
  e.centre = {mean[plane[0]], mean[plane[1]]};
  e.major = eigen.eigenvectors().col(1);
  e.sigma_major = std::sqrt(std::max(0.0, eigen.eigenvalues()[1]));
  e.sigma_minor = std::sqrt(std::max(0.0, eigen.eigenvalues()[0]));
  if (!(e.sigma_minor > 0)) {
    throw InputError(planner, "the skill's distribution has no area in the plane (it is a line)");
  }
  return e;
}

double mahalanobis_radius_of_mass(double mass) { return std::sqrt(-2 * std::log1p(-mass)); }

int tshix_samples_for_sweep_width(const learn::Skill& skill, double sweep_width) {
  // A shortest tour through n points spread over area A is about 0.7124 sqrt(n A) long
  // (Beardwood-Halton-Hammersley, uniform points); swept at width W it covers A when
  // n = A / (0.7124 W)^2.
  const PlaneEllipse e = plane_ellipse(skill, "tshix");
  const double s = mahalanobis_radius_of_mass(kTshixSweepMass);
  const double area = std::numbers::pi * s * s * e.sigma_major * e.sigma_minor;
  const double n = area / std::pow(0.7124 * sweep_width, 2);
  return static_cast<int>(std::clamp(std::round(n), 2.0, static_cast<double>(kMaxTshixSamples)));
}

GeometricPath coverage_path(const learn::Skill& skill, const CoverageOptions& options,
                            const Eigen::VectorXd& start, double sweep_width) {
  // Offset curves of a segment along the major axis (stadiums), one turn further out per
  // sweep width: constant spacing W everywhere, nested like the density's ellipses. The
  // segment's half-length c matches the stadium to the 2-sigma ellipse (semi-axes c + d and d
  // against 2 sigma_major and 2 sigma_minor); the turns go on until the stadium holds the
  // ellipse of `mass` (or the length runs out).
  const PlaneEllipse e = plane_ellipse(skill, "coverage");
  const double s = mahalanobis_radius_of_mass(options.mass);
  const double c = 2 * (e.sigma_major - e.sigma_minor);
  const double d_end = std::max(s * e.sigma_minor, s * e.sigma_major - c);
  const Eigen::Vector2d u = e.major, v(-e.major.y(), e.major.x());
  const double step = std::min(sweep_width / 4, 0.0005);  // m of arc between vertices
  if ((d_end / sweep_width) * (4 * c + 2 * std::numbers::pi * d_end) / step > 2e6)
    throw LimitError("sweep_width", "the coverage would take more than 2000000 vertices");

  // The stadium of offset d at shape parameter tau in [0, 4): the lower straight, the right
  // half circle, the upper straight, the left half circle. The same tau is the same normal
  // direction at every offset, so successive turns lie exactly one sweep width apart.
  constexpr double pi = std::numbers::pi;
  auto stadium = [&](double d, double tau) {
    Eigen::Vector2d local;
    if (tau < 1) {
      local = {-c + 2 * c * tau, -d};
    } else if (tau < 2) {
      const double angle = -pi / 2 + pi * (tau - 1);
      local = {c + d * std::cos(angle), d * std::sin(angle)};
    } else if (tau < 3) {
      local = {c - 2 * c * (tau - 2), d};
    } else {
      const double angle = pi / 2 + pi * (tau - 3);
      local = {-c + d * std::cos(angle), d * std::sin(angle)};
    }
    return Eigen::Vector2d(e.centre + local.x() * u + local.y() * v);
  };

  // Every other coordinate goes to the distribution's mean on the way in and stays there.
  std::vector<Eigen::VectorXd> vertices{start};
  auto vertex = [&](const Eigen::Vector2d& p) {
    Eigen::VectorXd q = e.mean;
    q[e.plane[0]] = p.x();
    q[e.plane[1]] = p.y();
    return q;
  };
  // turns counts whole turns and quarters of tau: the offset grows by W per turn.
  double turns = 0, length = 0;
  // A quarter width to start: the offset grows by W/4 along the first straight, which then
  // passes within W/2 of every point of the segment.
  const double d_start = sweep_width / 4;
  Eigen::Vector2d last(start[e.plane[0]], start[e.plane[1]]);
  for (;;) {
    const double d = d_start + sweep_width * turns;
    if (d > d_end) break;
    const double tau = 4 * (turns - std::floor(turns));
    const Eigen::Vector2d p = stadium(d, tau);
    length += (p - last).norm();
    if (options.length > 0 && length > options.length) break;
    vertices.push_back(vertex(p));
    last = p;
    // One arc step along the piece tau is on; a straight of no length is skipped.
    const bool straight = tau < 1 || (tau >= 2 && tau < 3);
    const double piece = straight ? 2 * c : pi * d;
    const double next_piece = std::floor(tau) + 1;
    const double advance = piece > step ? step / piece : next_piece - tau;
    turns += std::min(advance, next_piece - tau + 1e-12) / 4;
  }
  GeometricPath out;
  out.path.resize(static_cast<Eigen::Index>(vertices.size()), start.size());
  for (size_t i = 0; i < vertices.size(); ++i)
    out.path.row(static_cast<Eigen::Index>(i)) = vertices[i].transpose();
  return out;
}

}  // namespace seek::plan
