#include "services/planner/plan/planner.h"

#include <cmath>

#include "services/base/error.h"
#include "services/base/number_format.h"
#include "services/planner/plan/ergodic.h"
#include "services/planner/plan/ergodic_metric.h"
#include "services/planner/plan/feed_forward.h"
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

}  // namespace

std::string_view planner_name(const PlannerOptions& options) {
  // The variant's alternatives are in PlannerKind's order (static_assert in search_plan.h).
  return seek::planner_name(static_cast<PlannerKind>(options.index()));
}

void validate_plan_request(const learn::Skill& skill, const PlanRequest& request) {
  const auto d = static_cast<Eigen::Index>(skill.motion.size());
  require(d > 0, "skill.motion", "the skill has no motion coordinates");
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
                            }},
                 request.planner);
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
  return plan;
}

}  // namespace seek::plan
