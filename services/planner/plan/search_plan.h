#pragma once
// What a planner is asked for and what it returns: PlanRequest and SearchPlan.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "services/base/channel.h"
#include "services/base/planner_names.h"
#include "services/planner/plan/density.h"

namespace seek::plan {

// Where TSHIX draws its points from.
enum class SamplingTarget {
  kDistribution,     // rho itself: the paper's TSHIX
  kCoverageMatched,  // rho^2 normalised: a constant-speed tour then spends time in proportion to
                     // rho
};

// How Savitzky-Golay smoothing treats the first and last half-window (scipy's modes).
enum class SmoothingEdge { kInterp, kMirror, kNearest, kConstant };

// TSHIX (paper Sec. III-B-1): sample points, shortest open itinerary from the start, smooth.
struct TshixOptions {
  int samples = kDefaultTshixSamples;
  SamplingTarget sampling = SamplingTarget::kDistribution;
  int smoothing_window = 5;  // itinerary points, odd; 1 = no smoothing
  int smoothing_order = 2;
  SmoothingEdge smoothing_edge = SmoothingEdge::kInterp;
  bool resample_by_arc_length = false;  // uniform spacing along the path before smoothing
  int solver_kicks = 0;                 // iterated local search budget; 0 = the default for N
  // The sample count from the request's sweep width instead of `samples`: a tour that sweeps
  // the distribution's 90 % ellipse at spacing W (paths.h tshix_samples_for_sweep_width).
  bool at_sweep_width = false;
};

// Coverage at the request's sweep width (paths.h coverage_path): the mode first, outwards.
struct CoverageOptions {
  double mass = 0.99;  // of the distribution's ellipse the spiral reaches out to, (0, 1)
  double length = 0;   // m; 0 = until `mass`
};

// Archimedean spiral r = pitch * theta / (2 pi) from the start, in the first two translations.
struct SpiralOptions {
  double pitch = 0;       // m per turn; 0 = from the skill's spread
  double max_radius = 0;  // m; 0 = from the skill's spread
};

// Correlated random walk (Abu-Dakka et al. 2014), confined to the skill's exploration region
// or, unconfined, knowing only where to start (a searcher without demonstrations).
struct RandomWalkOptions {
  double step_length = 0;  // m (scaled); 0 = the demonstrators' speed times 0.1 s
  double length = 0;       // m (scaled); 0 = the length of a TSHIX plan of match_samples points
  double turn_std = 0.6;   // rad: heading change per step
  int match_samples = kDefaultTshixSamples;
  bool confined = true;
};

// Ergodic planning (paper Sec. III-B-2; ergodic.h has the maths).
enum class ErgodicAlgorithm { kSmc, kPto, kDirect };
enum class ErgodicInitialisation { kSmc, kTshix };
enum class Integrator { kSingle, kDouble };

struct ErgodicWeights {
  double control = 1e-4;  // effort, relative to moving at the step bound
  double speed = 1e-2;    // steps away from the bound (holds the length)
  double barrier = 100;   // leaving the metric's box
};

struct ErgodicOptions {
  ErgodicAlgorithm algorithm = ErgodicAlgorithm::kPto;
  ErgodicInitialisation initialisation = ErgodicInitialisation::kSmc;
  Integrator integrator = Integrator::kSingle;  // PTO's dynamics
  int coefficients = 0;                         // per dimension; 0 = 10 in 2-D, 8 in 3-D
  double length = 0;  // m (scaled); 0 = that of a TSHIX plan of match_samples points
  int match_samples = 300;
  int steps = 0;         // path discretisation; 0 = enough for the basis
  int iterations = 100;  // PTO descent iterations / direct objective evaluations
  ErgodicWeights weights;
  // Track the optimal search effort instead of the distribution itself (Stone's allocation
  // for detection at the request's sweep width: phi*(x) = max(0, ln(p(x) / lambda)), lambda
  // set by the path's budget W L). Needs sweep_width.
  bool optimal_effort = false;
};

// How a path becomes waypoints in time.
struct TimingOptions {
  double speed = 0;     // m/s (scaled); 0 = the demonstrators' moving median speed
  double duration = 0;  // s; if set, the speed is chosen to take this long (speed must be 0)
  double period = 0;    // s between waypoints; 0 = the skill's sample period
  double max_acceleration = 0.1;  // m/s^2 (scaled) at start and end
};

using PlannerOptions =
    std::variant<TshixOptions, ErgodicOptions, SpiralOptions, RandomWalkOptions, CoverageOptions>;
static_assert(
    std::is_same_v<
        std::variant_alternative_t<static_cast<size_t>(PlannerKind::kTshix), PlannerOptions>,
        TshixOptions> &&
        std::is_same_v<
            std::variant_alternative_t<static_cast<size_t>(PlannerKind::kErgodic), PlannerOptions>,
            ErgodicOptions> &&
        std::is_same_v<
            std::variant_alternative_t<static_cast<size_t>(PlannerKind::kSpiral), PlannerOptions>,
            SpiralOptions> &&
        std::is_same_v<std::variant_alternative_t<static_cast<size_t>(PlannerKind::kRandomWalk),
                                                  PlannerOptions>,
                       RandomWalkOptions> &&
        std::is_same_v<
            std::variant_alternative_t<static_cast<size_t>(PlannerKind::kCoverage), PlannerOptions>,
            CoverageOptions>,
    "PlannerOptions holds its alternatives in PlannerKind's order");

std::string_view planner_name(const PlannerOptions& options);

struct PlanRequest {
  PlannerOptions planner = TshixOptions{};
  TimingOptions timing;
  bool feed_forward = true;        // false: zero wrench (the paper's controller analysis)
  bool include_itinerary = false;  // keep TSHIX's sampled points and visit order in the plan
  std::uint64_t seed = 0;
  Eigen::VectorXd start;  // search-frame start; empty = the origin (continuations set it)
  SearchDensity density;  // what to search; the skill's exploration unless set
  // m: the width a pass catches the hole within (twice the catch radius at the plan's speed,
  // from a catch map); 0 = not known. Coverage, TSHIX at_sweep_width and optimal-effort ergodic
  // plan with it; every plan's statistics then forecast its detection.
  double sweep_width = 0;
};

// A plan's P(found by t) under the skill's distribution at the request's sweep width.
struct DetectionForecast {
  double covered_mass = 0;  // P(found) by the plan's end
  Eigen::VectorXd time;     // s
  Eigen::VectorXd found;    // P(found by time[i])
};

struct PlanStatistics {
  double itinerary_length = 0;  // m (scaled) through the sampled points, before smoothing
  double path_length = 0;       // m (scaled) of the waypoints
  double duration = 0;          // s
  double ergodic_metric = 0;   // coverage of the skill's exploration distribution (lower is better)
  DetectionForecast forecast;  // with a sweep width only
};

struct SearchPlan {
  std::string id;  // content hash, assigned where the plan is serialised
  std::string skill_id;
  PlanRequest request;
  std::vector<Channel> motion;
  std::vector<Channel> wrench;
  Eigen::VectorXd t;                 // s from the start of the plan, strictly increasing
  Eigen::MatrixXd pose;              // one row per waypoint, Skill::motion order, search frame
  Eigen::MatrixXd feed_forward;      // one row per waypoint, Skill::wrench order (N, Nm)
  Eigen::MatrixXd itinerary_points;  // TSHIX with include_itinerary: sampled points, one per row
  std::vector<int> itinerary_order;  // visit order: indices into itinerary_points
  PlanStatistics statistics;
};

}  // namespace seek::plan
