#include "services/planner/convert/plan_convert.h"

#include <cmath>

#include "services/base/error.h"
#include "services/planner/convert/message_hash.h"
#include "services/planner/convert/skill_convert.h"

namespace seek::convert {
namespace {

plan::SamplingTarget sampling_from_proto(v1::SamplingTarget target) {
  return target == v1::SAMPLING_TARGET_COVERAGE_MATCHED ? plan::SamplingTarget::kCoverageMatched
                                                        : plan::SamplingTarget::kDistribution;
}

v1::SamplingTarget sampling_to_proto(plan::SamplingTarget target) {
  return target == plan::SamplingTarget::kCoverageMatched ? v1::SAMPLING_TARGET_COVERAGE_MATCHED
                                                          : v1::SAMPLING_TARGET_DISTRIBUTION;
}

plan::SmoothingEdge edge_from_proto(v1::SmoothingEdge edge) {
  switch (edge) {
    case v1::SMOOTHING_EDGE_MIRROR:
      return plan::SmoothingEdge::kMirror;
    case v1::SMOOTHING_EDGE_NEAREST:
      return plan::SmoothingEdge::kNearest;
    case v1::SMOOTHING_EDGE_CONSTANT:
      return plan::SmoothingEdge::kConstant;
    default:
      return plan::SmoothingEdge::kInterp;
  }
}

v1::SmoothingEdge edge_to_proto(plan::SmoothingEdge edge) {
  switch (edge) {
    case plan::SmoothingEdge::kMirror:
      return v1::SMOOTHING_EDGE_MIRROR;
    case plan::SmoothingEdge::kNearest:
      return v1::SMOOTHING_EDGE_NEAREST;
    case plan::SmoothingEdge::kConstant:
      return v1::SMOOTHING_EDGE_CONSTANT;
    default:
      return v1::SMOOTHING_EDGE_INTERP;
  }
}

int checked_count(std::uint32_t value, const std::string& where) {
  if (value > 100000000u)
    throw LimitError(where, std::to_string(value) + " is far above any limit");
  return static_cast<int>(value);
}

template <class Field>
Eigen::MatrixXd matrix_from(const Field& values, Eigen::Index rows, Eigen::Index cols,
                            const std::string& where) {
  if (values.size() != rows * cols) {
    throw InputError(where, "has " + std::to_string(values.size()) + " values; expected " +
                                std::to_string(rows) + " x " + std::to_string(cols) +
                                ", row-major");
  }
  Eigen::MatrixXd out(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < cols; ++c) {
      const double v = values[static_cast<int>(r * cols + c)];
      if (!std::isfinite(v)) {
        throw InputError(where + "[" + std::to_string(r * cols + c) + "]",
                         "must be a finite number");
      }
      out(r, c) = v;
    }
  }
  return out;
}

template <class Field>
void append_row_major(const Eigen::MatrixXd& m, Field* field) {
  field->Reserve(static_cast<int>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) field->Add(m(r, c));
  }
}

}  // namespace

void rethrow_with_path_prefix(const InputError& error, const std::string& prefix) {
  const std::string where = error.where().empty() ? prefix : prefix + "." + error.where();
  if (dynamic_cast<const LimitError*>(&error)) throw LimitError(where, error.detail());
  throw InputError(where, error.detail());
}

plan::PlanRequest from_proto(const v1::PlanOptions& message, const std::string& path) {
  plan::PlanRequest request;
  switch (message.planner_case()) {
    case v1::PlanOptions::kErgodic: {
      const v1::ErgodicOptions& m = message.ergodic();
      const std::string at = path + ".ergodic";
      plan::ErgodicOptions o;
      o.algorithm = m.algorithm() == v1::ERGODIC_ALGORITHM_SMC ? plan::ErgodicAlgorithm::kSmc
                    : m.algorithm() == v1::ERGODIC_ALGORITHM_DIRECT
                        ? plan::ErgodicAlgorithm::kDirect
                        : plan::ErgodicAlgorithm::kPto;
      o.initialisation = m.initialisation() == v1::ERGODIC_INITIALISATION_TSHIX
                             ? plan::ErgodicInitialisation::kTshix
                             : plan::ErgodicInitialisation::kSmc;
      o.integrator = m.integrator() == v1::INTEGRATOR_DOUBLE ? plan::Integrator::kDouble
                                                             : plan::Integrator::kSingle;
      o.coefficients = checked_count(m.coefficients(), at + ".coefficients");
      o.length = m.length();
      if (m.match_samples() != 0)
        o.match_samples = checked_count(m.match_samples(), at + ".match_samples");
      o.steps = checked_count(m.steps(), at + ".steps");
      if (m.iterations() != 0) o.iterations = checked_count(m.iterations(), at + ".iterations");
      if (m.has_control_weight()) o.weights.control = m.control_weight();
      if (m.has_speed_weight()) o.weights.speed = m.speed_weight();
      if (m.has_barrier_weight()) o.weights.barrier = m.barrier_weight();
      o.optimal_effort = m.optimal_effort();
      request.planner = o;
      break;
    }
    case v1::PlanOptions::kSpiral: {
      plan::SpiralOptions o;
      o.pitch = message.spiral().pitch();
      o.max_radius = message.spiral().max_radius();
      request.planner = o;
      break;
    }
    case v1::PlanOptions::kCoverage: {
      plan::CoverageOptions o;
      if (message.coverage().mass() != 0) o.mass = message.coverage().mass();
      o.length = message.coverage().length();
      request.planner = o;
      break;
    }
    case v1::PlanOptions::kRandomWalk: {
      plan::RandomWalkOptions o;
      o.step_length = message.random_walk().step_length();
      o.length = message.random_walk().length();
      if (message.random_walk().turn_std() != 0) o.turn_std = message.random_walk().turn_std();
      o.confined = !message.random_walk().unconfined();
      if (message.random_walk().match_samples() != 0) {
        o.match_samples = checked_count(message.random_walk().match_samples(),
                                        path + ".random_walk.match_samples");
      }
      request.planner = o;
      break;
    }
    default: {  // TSHIX, also when no planner is named
      const v1::TshixOptions& m = message.tshix();
      const std::string at = path + ".tshix";
      plan::TshixOptions o;
      if (m.samples() != 0) o.samples = checked_count(m.samples(), at + ".samples");
      o.sampling = sampling_from_proto(m.sampling());
      if (m.smoothing_window() != 0)
        o.smoothing_window = checked_count(m.smoothing_window(), at + ".smoothing_window");
      if (m.has_smoothing_order())
        o.smoothing_order = checked_count(m.smoothing_order(), at + ".smoothing_order");
      o.smoothing_edge = edge_from_proto(m.smoothing_edge());
      o.resample_by_arc_length = m.resample_by_arc_length();
      o.solver_kicks = checked_count(m.solver_kicks(), at + ".solver_kicks");
      o.at_sweep_width = m.at_sweep_width();
      request.planner = o;
    }
  }
  const v1::TimingOptions& t = message.timing();
  request.timing.speed = t.speed();
  request.timing.duration = t.duration();
  request.timing.period = t.period();
  if (t.max_acceleration() != 0) request.timing.max_acceleration = t.max_acceleration();
  request.feed_forward = !message.without_feed_forward();
  request.include_itinerary = message.include_itinerary();
  request.seed = message.seed();
  request.sweep_width = message.sweep_width();
  request.start = matrix_from(message.start(), message.start_size(), 1, path + ".start");
  if (message.has_density()) {
    const v1::SearchDensity& density = message.density();
    const std::string at = path + ".density";
    if (density.has_mixture()) {
      request.density.kind = plan::SearchDensity::Kind::kMixture;
      const int d =
          density.mixture().components_size() > 0 ? density.mixture().components(0).mean_size() : 0;
      request.density.mixture = mixture_from_proto(density.mixture(), d, at + ".mixture");
    } else if (density.has_grid()) {
      const v1::DensityGrid& g = density.grid();
      plan::DensityGrid& grid = request.density.grid;
      request.density.kind = plan::SearchDensity::Kind::kGrid;
      grid.lower = matrix_from(g.lower(), g.lower_size(), 1, at + ".grid.lower");
      grid.upper = matrix_from(g.upper(), g.upper_size(), 1, at + ".grid.upper");
      for (int i = 0; i < g.cells_size(); ++i) {
        if (g.cells(i) > static_cast<std::uint32_t>(plan::kMaxDensityCells))
          throw LimitError(at + ".grid.cells[" + std::to_string(i) + "]",
                           "above the limit of " + std::to_string(plan::kMaxDensityCells));
        grid.cells.push_back(static_cast<int>(g.cells(i)));
      }
      if (g.mass_size() > plan::kMaxDensityCells)
        throw LimitError(at + ".grid.mass",
                         "above the limit of " + std::to_string(plan::kMaxDensityCells) + " cells");
      grid.mass = matrix_from(g.mass(), g.mass_size(), 1, at + ".grid.mass");
    }
  }
  return request;
}

v1::PlanOptions to_proto(const plan::PlanRequest& request) {
  v1::PlanOptions out;
  if (const auto* o = std::get_if<plan::TshixOptions>(&request.planner)) {
    v1::TshixOptions* m = out.mutable_tshix();
    m->set_samples(static_cast<std::uint32_t>(o->samples));
    m->set_sampling(sampling_to_proto(o->sampling));
    m->set_smoothing_window(static_cast<std::uint32_t>(o->smoothing_window));
    m->set_smoothing_order(static_cast<std::uint32_t>(o->smoothing_order));
    m->set_smoothing_edge(edge_to_proto(o->smoothing_edge));
    m->set_resample_by_arc_length(o->resample_by_arc_length);
    m->set_solver_kicks(static_cast<std::uint32_t>(o->solver_kicks));
    m->set_at_sweep_width(o->at_sweep_width);
  } else if (const auto* e = std::get_if<plan::ErgodicOptions>(&request.planner)) {
    v1::ErgodicOptions* m = out.mutable_ergodic();
    m->set_algorithm(e->algorithm == plan::ErgodicAlgorithm::kSmc ? v1::ERGODIC_ALGORITHM_SMC
                     : e->algorithm == plan::ErgodicAlgorithm::kDirect
                         ? v1::ERGODIC_ALGORITHM_DIRECT
                         : v1::ERGODIC_ALGORITHM_PTO);
    m->set_initialisation(e->initialisation == plan::ErgodicInitialisation::kTshix
                              ? v1::ERGODIC_INITIALISATION_TSHIX
                              : v1::ERGODIC_INITIALISATION_SMC);
    m->set_integrator(e->integrator == plan::Integrator::kDouble ? v1::INTEGRATOR_DOUBLE
                                                                 : v1::INTEGRATOR_SINGLE);
    m->set_coefficients(static_cast<std::uint32_t>(e->coefficients));
    m->set_length(e->length);
    m->set_match_samples(static_cast<std::uint32_t>(e->match_samples));
    m->set_steps(static_cast<std::uint32_t>(e->steps));
    m->set_iterations(static_cast<std::uint32_t>(e->iterations));
    m->set_control_weight(e->weights.control);
    m->set_speed_weight(e->weights.speed);
    m->set_barrier_weight(e->weights.barrier);
    m->set_optimal_effort(e->optimal_effort);
  } else if (const auto* s = std::get_if<plan::SpiralOptions>(&request.planner)) {
    out.mutable_spiral()->set_pitch(s->pitch);
    out.mutable_spiral()->set_max_radius(s->max_radius);
  } else if (const auto* w = std::get_if<plan::RandomWalkOptions>(&request.planner)) {
    out.mutable_random_walk()->set_step_length(w->step_length);
    out.mutable_random_walk()->set_length(w->length);
    out.mutable_random_walk()->set_turn_std(w->turn_std);
    out.mutable_random_walk()->set_match_samples(static_cast<std::uint32_t>(w->match_samples));
    out.mutable_random_walk()->set_unconfined(!w->confined);
  } else if (const auto* c = std::get_if<plan::CoverageOptions>(&request.planner)) {
    out.mutable_coverage()->set_mass(c->mass);
    out.mutable_coverage()->set_length(c->length);
  }
  v1::TimingOptions* t = out.mutable_timing();
  t->set_speed(request.timing.speed);
  t->set_duration(request.timing.duration);
  t->set_period(request.timing.period);
  t->set_max_acceleration(request.timing.max_acceleration);
  out.set_without_feed_forward(!request.feed_forward);
  out.set_include_itinerary(request.include_itinerary);
  out.set_seed(request.seed);
  out.set_sweep_width(request.sweep_width);
  for (Eigen::Index i = 0; i < request.start.size(); ++i) out.add_start(request.start[i]);
  if (request.density.kind == plan::SearchDensity::Kind::kMixture) {
    mixture_to_proto(request.density.mixture, out.mutable_density()->mutable_mixture());
  } else if (request.density.kind == plan::SearchDensity::Kind::kGrid) {
    grid_to_proto(request.density.grid, out.mutable_density()->mutable_grid());
  }
  return out;
}

void grid_to_proto(const plan::DensityGrid& grid, v1::DensityGrid* out) {
  for (Eigen::Index i = 0; i < grid.lower.size(); ++i) out->add_lower(grid.lower[i]);
  for (Eigen::Index i = 0; i < grid.upper.size(); ++i) out->add_upper(grid.upper[i]);
  for (int c : grid.cells) out->add_cells(static_cast<std::uint32_t>(c));
  for (Eigen::Index i = 0; i < grid.mass.size(); ++i) out->add_mass(grid.mass[i]);
}

std::string plan_content_id(const v1::SearchPlan& message) {
  v1::SearchPlan copy = message;
  copy.clear_id();
  return message_content_hash(copy);
}

v1::SearchPlan to_proto(const plan::SearchPlan& plan) {
  v1::SearchPlan out;
  out.set_skill_id(plan.skill_id);
  out.set_planner(std::string(plan::planner_name(plan.request.planner)));
  *out.mutable_options() = to_proto(plan.request);
  for (Channel c : plan.motion) out.add_motion(std::string(channel_name(c)));
  for (Channel c : plan.wrench) out.add_wrench(std::string(channel_name(c)));
  out.mutable_t()->Reserve(static_cast<int>(plan.t.size()));
  for (Eigen::Index i = 0; i < plan.t.size(); ++i) out.add_t(plan.t[i]);
  append_row_major(plan.pose, out.mutable_pose());
  append_row_major(plan.feed_forward, out.mutable_feed_forward());
  v1::PlanStatistics* s = out.mutable_statistics();
  s->set_itinerary_length(plan.statistics.itinerary_length);
  s->set_path_length(plan.statistics.path_length);
  s->set_duration(plan.statistics.duration);
  s->set_ergodic_metric(plan.statistics.ergodic_metric);
  s->set_waypoint_count(static_cast<std::uint32_t>(plan.t.size()));
  const plan::DetectionForecast& forecast = plan.statistics.forecast;
  if (forecast.time.size() > 0) {
    s->set_covered_mass(forecast.covered_mass);
    for (Eigen::Index i = 0; i < forecast.time.size(); ++i) {
      s->add_forecast_time(forecast.time[i]);
      s->add_forecast_found(forecast.found[i]);
    }
  }
  if (plan.itinerary_points.rows() > 0) {
    append_row_major(plan.itinerary_points, out.mutable_itinerary()->mutable_points());
    for (int index : plan.itinerary_order)
      out.mutable_itinerary()->add_order(static_cast<std::uint32_t>(index));
  }
  out.set_id(plan_content_id(out));
  return out;
}

plan::SearchPlan from_proto(const v1::SearchPlan& message, const std::string& path) {
  plan::SearchPlan plan;
  plan.skill_id = message.skill_id();
  plan.request = from_proto(message.options(), path + ".options");
  plan.motion = parse_channel_names({message.motion().begin(), message.motion().end()}, true,
                                    path + ".motion");
  plan.wrench = parse_channel_names({message.wrench().begin(), message.wrench().end()}, false,
                                    path + ".wrench");
  if (plan.motion.empty())
    throw InputError(path + ".motion", "a plan needs at least one motion coordinate");
  const Eigen::Index n = message.t_size();
  if (n == 0) throw InputError(path + ".t", "a plan needs at least one waypoint");
  plan.t = matrix_from(message.t(), n, 1, path + ".t");
  if (plan.t[0] != 0) throw InputError(path + ".t[0]", "the first waypoint must be at t = 0");
  for (Eigen::Index i = 1; i < n; ++i) {
    if (!(plan.t[i] > plan.t[i - 1])) {
      throw InputError(path + ".t[" + std::to_string(i) + "]",
                       "must be greater than the previous time");
    }
  }
  plan.pose =
      matrix_from(message.pose(), n, static_cast<Eigen::Index>(plan.motion.size()), path + ".pose");
  plan.feed_forward =
      matrix_from(message.feed_forward(), n, static_cast<Eigen::Index>(plan.wrench.size()),
                  path + ".feed_forward");
  const v1::PlanStatistics& s = message.statistics();
  plan.statistics = {s.itinerary_length(), s.path_length(), s.duration(), s.ergodic_metric(), {}};
  if (s.forecast_time_size() != s.forecast_found_size())
    throw InputError(path + ".statistics.forecast_found", "needs one value per forecast_time");
  plan.statistics.forecast.covered_mass = s.covered_mass();
  plan.statistics.forecast.time =
      matrix_from(s.forecast_time(), s.forecast_time_size(), 1, path + ".statistics.forecast_time");
  plan.statistics.forecast.found = matrix_from(s.forecast_found(), s.forecast_found_size(), 1,
                                               path + ".statistics.forecast_found");
  if (message.has_itinerary() && message.itinerary().points_size() > 0) {
    const auto d = static_cast<Eigen::Index>(plan.motion.size());
    const Eigen::Index count = message.itinerary().points_size() / d;
    plan.itinerary_points =
        matrix_from(message.itinerary().points(), count, d, path + ".itinerary.points");
    for (std::uint32_t index : message.itinerary().order()) {
      if (index >= count)
        throw InputError(path + ".itinerary.order", "indexes a point that does not exist");
      plan.itinerary_order.push_back(static_cast<int>(index));
    }
  }
  const std::string content_id = plan_content_id(message);
  if (!message.id().empty() && message.id() != content_id) {
    throw InputError(path + ".id", "'" + message.id() + "' does not match the content hash '" +
                                       content_id +
                                       "': the plan was edited. Clear the id to accept the edit");
  }
  plan.id = content_id;
  return plan;
}

void select_planner(PlannerKind kind, v1::PlanOptions* options) {
  switch (kind) {
    case PlannerKind::kTshix:
      options->mutable_tshix();
      return;
    case PlannerKind::kErgodic:
      options->mutable_ergodic();
      return;
    case PlannerKind::kSpiral:
      options->mutable_spiral();
      return;
    case PlannerKind::kRandomWalk:
      options->mutable_random_walk();
      return;
    case PlannerKind::kCoverage:
      options->mutable_coverage();
      return;
  }
}

}  // namespace seek::convert
