#include "services/planner/plan/planner.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "services/base/error.h"
#include "services/base/number_format.h"
#include "services/planner/plan/ergodic.h"
#include "services/planner/plan/ergodic_metric.h"
#include "services/planner/plan/feed_forward.h"
#include "services/planner/plan/optimal_search.h"
#include "services/planner/plan/paths.h"
#include "services/planner/plan/savitzky_golay.h"
#include "services/planner/plan/time_parameterisation.h"

namespace seek::plan {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

void require(bool condition, const std::string& field, const std::string& expected) {
  if (!condition) throw InputError(field, expected);
}

bool finite_non_negative(double value) { return std::isfinite(value) && value >= 0; }

void validate_tshix(const TshixOptions& o) {
  if (o.samples > kMaxTshixSamples) {
    throw LimitError("tshix.samples", std::to_string(o.samples) + " is above the limit of " +
                                          std::to_string(kMaxTshixSamples) + " samples");
  }
  require(o.samples >= 2, "tshix.samples",
          std::to_string(o.samples) + " is too few; a search needs at least 2 samples");
  require(o.solver_kicks >= 0 && o.solver_kicks <= 10000000, "tshix.solver_kicks",
          "must be in 0..10000000 (0 = the default for the sample count)");
  // The itinerary has the start plus one point per sample.
  validate_savitzky_golay(o.smoothing_window, o.smoothing_order, o.samples + 1,
                          "tshix.smoothing_window");
}

void validate_ergodic(const learn::Skill& skill, const ErgodicOptions& o) {
  require(o.coefficients >= 0 && o.coefficients <= 40, "ergodic.coefficients",
          "must be in 1..40 per dimension (0 = the default)");
  require(finite_non_negative(o.length), "ergodic.length",
          "must be >= 0 m (0 = a TSHIX plan's length)");
  require(o.match_samples >= 2 && o.match_samples <= kMaxTshixSamples, "ergodic.match_samples",
          "must be in 2..20000");
  require(o.steps >= 0 && o.steps <= 20000, "ergodic.steps",
          "must be in 0..20000 (0 = from the basis)");
  if (o.iterations > 100000) throw LimitError("ergodic.iterations", "must be at most 100000");
  require(o.iterations >= 1, "ergodic.iterations", "must be at least 1");
  require(finite_non_negative(o.weights.control) && finite_non_negative(o.weights.speed) &&
              finite_non_negative(o.weights.barrier),
          "ergodic.weights", "must be >= 0");
  const int moving = moving_dimension(skill.exploration.mixture);
  require(moving >= 1 && moving <= kMaxErgodicDimensions, "ergodic",
          "ergodic planning serves 1 to " + std::to_string(kMaxErgodicDimensions) +
              " moving coordinates; this skill has " + std::to_string(moving));
  const int k = o.coefficients > 0 ? o.coefficients : default_coefficients_per_dimension(moving);
  if (std::pow(static_cast<double>(k), moving) > 200000) {
    throw LimitError("ergodic.coefficients", std::to_string(k) + "^" + std::to_string(moving) +
                                                 " basis functions are above the limit of 200000");
  }
}

double default_speed(const learn::Skill& skill) { return skill.timing.moving_speed_median; }

// The sweep width against the distribution it searches: positive, finite, and narrower than
// the distribution's own extent (a width that catches everything at once is not a search).
void validate_sweep_width(const learn::Skill& skill, const PlanRequest& request) {
  const double w = request.sweep_width;
  require(std::isfinite(w) && w >= 0, "sweep_width",
          "must be a positive width in m (twice the catch radius at the plan's speed)");
  const bool needed = std::holds_alternative<CoverageOptions>(request.planner) ||
                      (std::holds_alternative<TshixOptions>(request.planner) &&
                       std::get<TshixOptions>(request.planner).at_sweep_width) ||
                      (std::holds_alternative<ErgodicOptions>(request.planner) &&
                       std::get<ErgodicOptions>(request.planner).optimal_effort);
  if (needed) {
    require(w > 0, "sweep_width",
            std::string("is needed by ") + std::string(planner_name(request.planner)) +
                " at a sweep width: twice the catch radius at the plan's speed, from a catch map "
                "(seek-sim --catch-map), e.g. 0.0013 m");
  }
  if (w > 0) {
    const PlaneEllipse e = plane_ellipse(skill, "sweep_width");
    char text[160];
    std::snprintf(text, sizeof text,
                  "%.4g m is wider than the distribution it searches (3 sigma = %.4g m across "
                  "its narrow axis): give the catch width, not the search region",
                  w, 3 * e.sigma_minor);
    require(w <= 3 * e.sigma_minor, "sweep_width", text);
  }
}

// Stone's optimal search effort for a Gaussian at sweep width W and path length L: effort
// phi*(m) = (r^2 - m^2) / 2 at Mahalanobis distance m < r, where its integral pi sigma_1
// sigma_2 r^4 / 4 is the area W L the path sweeps. As a grid over the plane (other
// coordinates held at the mean), for the ergodic planner to track.
DensityGrid optimal_effort_grid(const learn::Skill& skill, double sweep_width, double length) {
  const PlaneEllipse e = plane_ellipse(skill, "ergodic.optimal_effort");
  const double r =
      std::pow(4 * sweep_width * length / (std::numbers::pi * e.sigma_major * e.sigma_minor), 0.25);
  const auto d = e.mean.size();
  constexpr int kCells = 24;  // per plane axis: the effort varies smoothly, a cell is r sigma / 12
  DensityGrid grid;
  grid.lower = grid.upper = e.mean;
  grid.cells.assign(static_cast<std::size_t>(d), 1);
  // The grid's box in the plane's own axes: it holds the ellipse of radius r.
  const Eigen::Vector2d half =
      r * Eigen::Vector2d(std::hypot(e.sigma_major * e.major.x(), e.sigma_minor * e.major.y()),
                          std::hypot(e.sigma_major * e.major.y(), e.sigma_minor * e.major.x()));
  for (int a = 0; a < 2; ++a) {
    grid.lower[e.plane[a]] = e.centre[a] - half[a];
    grid.upper[e.plane[a]] = e.centre[a] + half[a];
    grid.cells[static_cast<std::size_t>(e.plane[a])] = kCells;
  }
  grid.mass = Eigen::VectorXd::Zero(grid.size());
  const Eigen::Vector2d minor(-e.major.y(), e.major.x());
  for (Eigen::Index i = 0; i < grid.size(); ++i) {
    const Eigen::VectorXd x = grid.centre(i);
    const Eigen::Vector2d offset = Eigen::Vector2d(x[e.plane[0]], x[e.plane[1]]) - e.centre;
    const double m2 = std::pow(offset.dot(e.major) / e.sigma_major, 2) +
                      std::pow(offset.dot(minor) / e.sigma_minor, 2);
    grid.mass[i] = std::max(0.0, 0.5 * (r * r - m2));
  }
  const double total = grid.mass.sum();
  if (!(total > 0)) throw InputError("sweep_width", "leaves the optimal effort no cell to search");
  grid.mass /= total;
  return grid;
}

}  // namespace

std::string_view planner_name(const PlannerOptions& options) {
  // The variant's alternatives are in PlannerKind's order (static_assert in search_plan.h).
  return seek::planner_name(static_cast<PlannerKind>(options.index()));
}

void validate_plan_request(const learn::Skill& skill, const PlanRequest& request) {
  const auto d = static_cast<Eigen::Index>(skill.motion.size());
  require(d > 0, "skill.motion", "the skill has no motion coordinates");
  validate_sweep_width(skill, request);
  std::visit(Overloaded{[](const TshixOptions& o) { validate_tshix(o); },
                        [&skill](const ErgodicOptions& o) { validate_ergodic(skill, o); },
                        [](const SpiralOptions& o) {
                          require(finite_non_negative(o.pitch), "spiral.pitch",
                                  "must be >= 0 m (0 = from the skill)");
                          require(finite_non_negative(o.max_radius), "spiral.max_radius",
                                  "must be >= 0 m (0 = from the skill)");
                        },
                        [](const RandomWalkOptions& o) {
                          require(finite_non_negative(o.step_length), "random_walk.step_length",
                                  "must be >= 0 m");
                          require(finite_non_negative(o.length), "random_walk.length",
                                  "must be >= 0 m");
                          require(finite_non_negative(o.turn_std), "random_walk.turn_std",
                                  "must be >= 0 rad");
                          require(o.match_samples >= 2 && o.match_samples <= kMaxTshixSamples,
                                  "random_walk.match_samples", "must be in 2..20000");
                        },
                        [](const CoverageOptions& o) {
                          require(o.mass > 0 && o.mass < 1, "coverage.mass",
                                  "must be a probability in (0, 1), e.g. 0.99");
                          require(finite_non_negative(o.length), "coverage.length",
                                  "must be >= 0 m (0 = until the mass)");
                        }},
             request.planner);

  const TimingOptions& t = request.timing;
  require(finite_non_negative(t.speed), "timing.speed",
          "must be a positive speed in m/s (0 = the skill's)");
  require(finite_non_negative(t.duration), "timing.duration", "must be a positive duration in s");
  require(!(t.speed > 0 && t.duration > 0), "timing.duration",
          "give a speed or a duration, not both");
  require(finite_non_negative(t.period) && (t.period == 0 || (t.period >= 1e-4 && t.period <= 1.0)),
          "timing.period", "must be between 0.0001 and 1 s (0 = the skill's sample period)");
  require(std::isfinite(t.max_acceleration) && t.max_acceleration > 0, "timing.max_acceleration",
          "must be a positive acceleration in m/s^2");
  if (t.speed == 0 && t.duration == 0) {
    require(default_speed(skill) > 0, "timing.speed",
            "the skill records no movement speed; give a speed or a duration");
  }
  if (request.start.size() != 0) {
    require(request.start.size() == d, "start",
            "has " + std::to_string(request.start.size()) + " values; expected " +
                std::to_string(d) + " (one per motion coordinate)");
    require(request.start.allFinite(), "start", "must be finite");
  }
}

SearchPlan make_plan(const learn::Skill& skill, const PlanRequest& request,
                     const CancellationCheck& cancelled) {
  if (request.density.kind != SearchDensity::Kind::kSkill) {
    // A density instead of the skill's exploration: plan the skill that has it.
    validate_density(skill, request.density, "density");
    learn::Skill searched = skill;
    searched.exploration.mixture = search_mixture(skill, request.density);
    const auto* tshix = std::get_if<TshixOptions>(&request.planner);
    if (tshix && tshix->sampling == SamplingTarget::kCoverageMatched &&
        searched.exploration.mixture.components.size() > kMaxSquaredComponents) {
      throw LimitError("tshix.sampling",
                       "coverage-matched sampling squares the density's " +
                           std::to_string(searched.exploration.mixture.components.size()) +
                           " components; it serves up to " + std::to_string(kMaxSquaredComponents) +
                           ". Sample the density itself (SAMPLING_TARGET_DISTRIBUTION)");
    }
    PlanRequest inner = request;
    inner.density = {};
    SearchPlan plan = make_plan(searched, inner, cancelled);
    plan.request = request;
    return plan;
  }
  validate_plan_request(skill, request);
  const auto d = static_cast<Eigen::Index>(skill.motion.size());
  const Eigen::VectorXd start = request.start.size() ? request.start : Eigen::VectorXd::Zero(d);
  const Eigen::VectorXd scales = skill.length_scales();

  if (const auto* ergodic = std::get_if<ErgodicOptions>(&request.planner);
      ergodic && ergodic->optimal_effort) {
    // Plan the optimal effort as the searched density, at the length the plan would have had.
    ErgodicOptions inner_options = *ergodic;
    inner_options.optimal_effort = false;
    if (inner_options.length == 0) {
      inner_options.length =
          reference_tshix_length(skill, ergodic->match_samples, start, request.seed, cancelled);
    }
    PlanRequest inner = request;
    inner.planner = inner_options;
    inner.density.kind = SearchDensity::Kind::kGrid;
    inner.density.grid = optimal_effort_grid(skill, request.sweep_width, inner_options.length);
    inner.sweep_width = 0;  // scored and forecast once, below, against the skill's distribution
    SearchPlan plan = make_plan(skill, inner, cancelled);
    plan.request = request;
    plan.statistics.ergodic_metric = ergodic_metric(skill.exploration.mixture, plan.t, plan.pose);
    plan.statistics.forecast =
        forecast_detection(skill.exploration.mixture, search_plane(skill, "sweep_width"), plan.t,
                           plan.pose, request.sweep_width);
    return plan;
  }
  PlannerOptions planner = request.planner;
  if (auto* tshix = std::get_if<TshixOptions>(&planner); tshix && tshix->at_sweep_width)
    tshix->samples = tshix_samples_for_sweep_width(skill, request.sweep_width);

  const GeometricPath geometry =
      std::visit(Overloaded{[&](const TshixOptions& o) {
                              return tshix_path(skill, o, start, request.seed, cancelled);
                            },
                            [&](const ErgodicOptions& o) {
                              return ergodic_path(skill, o, start, request.seed, cancelled);
                            },
                            [&](const SpiralOptions& o) { return spiral_path(skill, o, start); },
                            [&](const RandomWalkOptions& o) {
                              return random_walk_path(skill, o, start, request.seed, cancelled);
                            },
                            [&](const CoverageOptions& o) {
                              return coverage_path(skill, o, start, request.sweep_width);
                            }},
                 planner);
  throw_if_cancelled(cancelled);

  // Timing: the speed, or the speed that takes the requested duration.
  const TimingOptions& timing = request.timing;
  const double length = polyline_length(geometry.path, scales);
  const double period = timing.period > 0 ? timing.period : skill.timing.sample_period;
  double speed = timing.speed > 0 ? timing.speed : default_speed(skill);
  if (timing.duration > 0)
    speed = speed_for_duration(length, timing.duration, timing.max_acceleration);
  const double expected_duration = length / speed + speed / timing.max_acceleration;
  if (expected_duration / period > static_cast<double>(kMaxWaypoints)) {
    throw LimitError("timing.period", "the plan would have about " +
                                          format_double(std::round(expected_duration / period)) +
                                          " waypoints, above the limit of " +
                                          std::to_string(kMaxWaypoints) +
                                          "; use a longer period or fewer samples");
  }
  const TimedPath timed =
      time_parameterise(geometry.path, scales, speed, timing.max_acceleration, period);

  SearchPlan plan;
  plan.skill_id = skill.id;
  plan.request = request;
  plan.motion = skill.motion;
  plan.wrench = skill.wrench;
  plan.t = timed.t;
  plan.pose = timed.pose;
  plan.feed_forward = request.feed_forward
                          ? feed_forward_wrench(skill, timed.t, timed.pose)
                          : Eigen::MatrixXd::Zero(timed.pose.rows(),
                                                  static_cast<Eigen::Index>(skill.wrench.size()));
  if (request.include_itinerary) {
    plan.itinerary_points = geometry.points;
    plan.itinerary_order = geometry.order;
  }
  plan.statistics.itinerary_length = geometry.itinerary_length;
  plan.statistics.path_length = timed.path_length;
  plan.statistics.duration = timed.duration;
  plan.statistics.ergodic_metric = ergodic_metric(skill.exploration.mixture, timed.t, timed.pose);
  if (request.sweep_width > 0) {
    plan.statistics.forecast =
        forecast_detection(skill.exploration.mixture, search_plane(skill, "sweep_width"), timed.t,
                           timed.pose, request.sweep_width);
  }
  return plan;
}

}  // namespace seek::plan
