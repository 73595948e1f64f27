// seekctl plan: skill (JSON) -> search plan (CSV or JSON), in-process.

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>

#include "clients/seekctl/commands.h"
#include "clients/seekctl/documents.h"
#include "clients/seekctl/remote.h"
#include "seek/v1/planner.grpc.pb.h"
#include "services/base/error.h"
#include "services/base/planner_names.h"
#include "services/planner/convert/plan_convert.h"
#include "services/planner/plan/planner.h"

namespace seek::cli {
namespace {

// The planner core's own option structs: their defaults are seekctl plan's.
struct PlanArguments {
  std::string skill;
  std::string planner{planner_name(PlannerKind::kTshix)};
  std::uint64_t seed = 0;
  plan::TshixOptions tshix;
  plan::ErgodicOptions ergodic;
  plan::SpiralOptions spiral;
  plan::RandomWalkOptions walk;
  plan::CoverageOptions coverage;
  plan::TimingOptions timing;
  bool no_feed_forward = false;
  bool include_itinerary = false;
  double sweep_width = 0;
  std::vector<double> start;
  std::string output;
  bool quiet = false;
  RemoteOptions remote;
};

template <typename Enum>
using Names = std::vector<std::pair<std::string, Enum>>;

// An option that names one of an enum's values; its default is the value `target` holds.
template <typename Enum>
CLI::Option* add_choice(CLI::App* app, const std::string& flag, Enum& target,
                        const Names<Enum>& names, const std::string& help) {
  std::vector<std::string> keys;
  std::string current;
  for (const auto& [name, value] : names) {
    keys.push_back(name);
    if (value == target) current = name;
  }
  return app
      ->add_option_function<std::string>(
          flag,
          [&target, names](const std::string& given) {
            for (const auto& [name, value] : names)
              if (name == given) target = value;
          },
          help)
      ->check(CLI::IsMember(keys))
      ->default_str(current);
}

// The request fields of the planner core, as seekctl's options.
const std::map<std::string, std::string> kOptionOfField = {
    {"tshix.samples", "--samples"},
    {"tshix.smoothing_window", "--window"},
    {"tshix.solver_kicks", "--kicks"},
    {"timing.speed", "--speed"},
    {"timing.duration", "--duration"},
    {"timing.period", "--period"},
    {"timing.max_acceleration", "--max-acceleration"},
    {"start", "--start"},
    {"spiral.pitch", "--pitch"},
    {"spiral.max_radius", "--max-radius"},
    {"random_walk.step_length", "--step-length"},
    {"random_walk.length", "--length"},
    {"ergodic.coefficients", "--coefficients"},
    {"ergodic.length", "--ergodic-length"},
    {"ergodic.match_samples", "--match-samples"},
    {"ergodic.steps", "--steps"},
    {"ergodic.iterations", "--iterations"},
    {"ergodic", "--planner ergodic"},
    {"sweep_width", "--sweep-width"},
    {"coverage.mass", "--coverage-mass"},
    {"coverage.length", "--coverage-length"}};

[[noreturn]] void rethrow_as_option(const InputError& e) {
  const auto option = kOptionOfField.find(e.where());
  const std::string where = option != kOptionOfField.end() ? option->second : e.where();
  if (dynamic_cast<const LimitError*>(&e)) throw LimitError(where, e.detail());
  throw InputError(where, e.detail());
}

plan::PlanRequest request_from(const PlanArguments& args) {
  plan::PlanRequest request;
  switch (*planner_kind(args.planner)) {  // checked by --planner
    case PlannerKind::kTshix:
      request.planner = args.tshix;
      break;
    case PlannerKind::kErgodic:
      request.planner = args.ergodic;
      break;
    case PlannerKind::kSpiral:
      request.planner = args.spiral;
      break;
    case PlannerKind::kCoverage:
      request.planner = args.coverage;
      break;
    case PlannerKind::kRandomWalk:
      request.planner = args.walk;
      break;
  }
  request.timing = args.timing;
  request.feed_forward = !args.no_feed_forward;
  request.include_itinerary = args.include_itinerary;
  request.seed = args.seed;
  request.sweep_width = args.sweep_width;
  request.start = Eigen::Map<const Eigen::VectorXd>(args.start.data(),
                                                    static_cast<Eigen::Index>(args.start.size()));
  return request;
}

void print_summary(const v1::SearchPlan& message, double seconds) {
  const v1::PlanStatistics& s = message.statistics();
  std::printf("plan %s (%s) for skill %s\n", message.id().c_str(), message.planner().c_str(),
              message.skill_id().c_str());
  std::printf("  waypoints %u over %.2f s; path %.1f mm", s.waypoint_count(), s.duration(),
              s.path_length() * 1000);
  if (message.planner() == planner_name(PlannerKind::kTshix))
    std::printf(" (itinerary through the samples %.1f mm)", s.itinerary_length() * 1000);
  std::printf("\n  ergodic metric %.4g against the exploration distribution\n", s.ergodic_metric());
  if (s.forecast_time_size() > 0) {
    // The forecast at a quarter, half and the whole of the plan, and the time to half found.
    const int n = s.forecast_time_size();
    std::printf(
        "  at sweep width %.2f mm: P(found) %.2f by %.0f s, %.2f by %.0f s, %.2f by the "
        "end (%.0f s)\n",
        message.options().sweep_width() * 1000, s.forecast_found(n / 4), s.forecast_time(n / 4),
        s.forecast_found(n / 2), s.forecast_time(n / 2), s.covered_mass(), s.forecast_time(n - 1));
  }
  std::printf("  planned in %.2f ms\n", seconds * 1000);
}

v1::SearchPlan plan_remotely(const LoadedSkill& loaded, const plan::PlanRequest& request,
                             const RemoteOptions& remote) {
  v1::PlanRequest message;
  *message.mutable_skill() = loaded.message;
  *message.mutable_options() = convert::to_proto(request);
  return call<v1::Planner>(remote, &v1::Planner::Stub::PlanSearch, message, "PlanSearch");
}

void run_plan(const PlanArguments& args) {
  const LoadedSkill loaded = load_skill(args.skill);
  const plan::PlanRequest request = request_from(args);
  const auto begin = std::chrono::steady_clock::now();
  v1::SearchPlan message;
  plan::SearchPlan plan;
  if (args.remote.remote()) {
    // Errors name the request's fields (options.tshix.samples); seekctl names its options.
    try {
      message = plan_remotely(loaded, request, args.remote);
    } catch (const InputError& e) {
      const std::string detail = e.detail();
      const size_t colon = detail.find(": ");
      const std::string field = colon == std::string::npos ? "" : detail.substr(0, colon);
      if (field.rfind("options.", 0) == 0) {
        rethrow_as_option(dynamic_cast<const LimitError*>(&e)
                              ? LimitError(field.substr(8), detail.substr(colon + 2))
                              : InputError(field.substr(8), detail.substr(colon + 2)));
      }
      throw;
    }
    plan = convert::from_proto(message, "plan");
  } else {
    try {
      plan = plan::make_plan(loaded.skill, request);
    } catch (const InputError& e) {
      rethrow_as_option(e);
    }
    message = convert::to_proto(plan);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  if (!args.output.empty()) write_plan(args.output, message, plan);
  if (!args.quiet) {
    print_summary(message, seconds);
    if (!args.output.empty()) std::printf("wrote %s\n", args.output.c_str());
  }
}

}  // namespace

void add_plan_command(CLI::App& app, Action& run) {
  auto args = std::make_shared<PlanArguments>();
  CLI::App* plan = app.add_subcommand(
      "plan", "Plan a search from a skill with one of the planners (--planner): " +
                  planner_name_list() + ".");
  plan->add_option("skill", args->skill, "Skill JSON written by `seekctl fit`")->required();
  plan->add_option("--planner", args->planner, planner_summary_list())
      ->check(CLI::IsMember(planner_names()))
      ->capture_default_str();
  plan->add_option("--seed", args->seed,
                   "Random seed: the same skill, options and seed give the same plan")
      ->capture_default_str();

  const std::string tshix = "TSHIX";
  plan->add_option("--samples", args->tshix.samples,
                   "Points sampled from the exploration distribution (2..20000)")
      ->capture_default_str()
      ->group(tshix);
  add_choice(plan, "--sampling", args->tshix.sampling,
             {{"paper", plan::SamplingTarget::kDistribution},
              {"coverage", plan::SamplingTarget::kCoverageMatched}},
             "paper: sample rho, as the paper; coverage: sample rho^2 so that the tour's time "
             "matches rho")
      ->group(tshix);
  plan->add_option("--window", args->tshix.smoothing_window,
                   "Savitzky-Golay window in itinerary points, odd; 1 = no smoothing")
      ->capture_default_str()
      ->group(tshix);
  plan->add_option("--order", args->tshix.smoothing_order,
                   "Savitzky-Golay polynomial order, below the window")
      ->capture_default_str()
      ->group(tshix);
  add_choice(plan, "--edge", args->tshix.smoothing_edge,
             {{"interp", plan::SmoothingEdge::kInterp},
              {"mirror", plan::SmoothingEdge::kMirror},
              {"nearest", plan::SmoothingEdge::kNearest},
              {"constant", plan::SmoothingEdge::kConstant}},
             "Savitzky-Golay edge mode (as scipy)")
      ->group(tshix);
  plan->add_flag("--arc-length", args->tshix.resample_by_arc_length,
                 "Resample the itinerary uniformly by arc length before smoothing")
      ->group(tshix);
  plan->add_option("--kicks", args->tshix.solver_kicks,
                   "Itinerary solver budget (iterated local search kicks); 0 = one per sample")
      ->capture_default_str()
      ->group(tshix);
  plan->add_flag("--at-sweep-width", args->tshix.at_sweep_width,
                 "Sample as many points as a tour at --sweep-width spacing over the "
                 "distribution's 90 % ellipse needs, instead of --samples")
      ->group(tshix);
  plan->add_flag("--include-itinerary", args->include_itinerary,
                 "Keep the sampled points and visit order in plan.json (for plots)")
      ->group(tshix);

  const std::string ergodic = "Ergodic";
  add_choice(plan, "--algorithm", args->ergodic.algorithm,
             {{"smc", plan::ErgodicAlgorithm::kSmc},
              {"pto", plan::ErgodicAlgorithm::kPto},
              {"direct", plan::ErgodicAlgorithm::kDirect}},
             "smc (feedback law), pto (Miller & Murphey's optimiser) or direct (L-BFGS on the "
             "waypoints)")
      ->group(ergodic);
  add_choice(
      plan, "--initialisation", args->ergodic.initialisation,
      {{"smc", plan::ErgodicInitialisation::kSmc}, {"tshix", plan::ErgodicInitialisation::kTshix}},
      "Where pto and direct start")
      ->group(ergodic);
  add_choice(plan, "--integrator", args->ergodic.integrator,
             {{"single", plan::Integrator::kSingle}, {"double", plan::Integrator::kDouble}},
             "pto's dynamics: single or double integrator")
      ->group(ergodic);
  plan->add_option("--coefficients", args->ergodic.coefficients,
                   "Fourier coefficients per dimension; 0 = 10 in 2-D, 8 in 3-D")
      ->capture_default_str()
      ->group(ergodic);
  plan->add_option("--ergodic-length", args->ergodic.length,
                   "m along the path; 0 = the length of a TSHIX plan of --match-samples points")
      ->capture_default_str()
      ->group(ergodic);
  plan->add_option("--match-samples", args->ergodic.match_samples,
                   "TSHIX sample count whose length the plan matches")
      ->capture_default_str()
      ->group(ergodic);
  plan->add_option("--steps", args->ergodic.steps,
                   "Path discretisation; 0 = from the basis resolution")
      ->capture_default_str()
      ->group(ergodic);
  plan->add_option("--iterations", args->ergodic.iterations,
                   "Budget: pto iterations or direct evaluations")
      ->capture_default_str()
      ->group(ergodic);
  plan->add_flag("--optimal-effort", args->ergodic.optimal_effort,
                 "Track Stone's optimal search effort at --sweep-width for the path's length, "
                 "not the distribution itself")
      ->group(ergodic);

  const std::string search = "Search at a sweep width";
  plan->add_option("--sweep-width", args->sweep_width,
                   "m: twice the catch radius at the plan's speed (a seek-sim catch map's); "
                   "needed by coverage, --at-sweep-width and --optimal-effort, and with it every "
                   "plan forecasts P(found by t)")
      ->check(kPositive)
      ->group(search);
  plan->add_option("--coverage-mass", args->coverage.mass,
                   "coverage: the distribution's ellipse of this mass is swept, (0, 1)")
      ->capture_default_str()
      ->group(search);
  plan->add_option("--coverage-length", args->coverage.length,
                   "coverage: m of path at most; 0 = until --coverage-mass")
      ->capture_default_str()
      ->group(search);

  const std::string baselines = "Baselines";
  plan->add_option("--pitch", args->spiral.pitch, "spiral: m per turn; 0 = from the skill")
      ->group(baselines);
  plan->add_option("--max-radius", args->spiral.max_radius, "spiral: m; 0 = from the skill")
      ->group(baselines);
  plan->add_option("--step-length", args->walk.step_length,
                   "random_walk: m per step; 0 = from the skill")
      ->group(baselines);
  plan->add_option("--length", args->walk.length,
                   "random_walk: m in all; 0 = a 300-point TSHIX plan's")
      ->group(baselines);

  const std::string timing = "Timing";
  auto* speed = plan->add_option("--speed", args->timing.speed,
                                 "m/s along the path; default the demonstrators' speed")
                    ->check(kPositive)
                    ->group(timing);
  plan->add_option("--duration", args->timing.duration, "s for the whole plan, instead of a speed")
      ->check(kPositive)
      ->excludes(speed)
      ->group(timing);
  plan->add_option("--period", args->timing.period,
                   "s between waypoints; default the demonstrations' sample period")
      ->check(kPositive)
      ->group(timing);
  plan->add_option("--max-acceleration", args->timing.max_acceleration,
                   "m/s^2 at the start and the end")
      ->check(kPositive)
      ->capture_default_str()
      ->group(timing);
  plan->add_flag("--no-feed-forward", args->no_feed_forward,
                 "Zero wrench at every waypoint (no dynamics model)")
      ->group(timing);
  plan->add_option("--start", args->start,
                   "Search-frame start, one value per motion coordinate (continuations)")
      ->delimiter(',')
      ->group(timing);

  plan->add_option("-o,--output", args->output,
                   "Write the plan: .csv (t, pose, wrench) or .json (everything)");
  plan->add_flag("-q,--quiet", args->quiet, "Do not print the summary");
  add_remote_options(plan, args->remote);
  plan->callback([&run, args] { run = [args] { run_plan(*args); }; });
}

}  // namespace seek::cli
