// TSHIX planning: whole plans in 2-D and 3-D, the itinerary solver's quality against long runs
// of itself, the Beardwood-Halton-Hammersley estimate and the Python references
// (reference/tsp_reference.py: the paper's GA reconstructed, networkx Christofides), and the
// speed-up against the paper's own times (Core2 Quad Q9400: a cross-machine comparison).

#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "services/planner/plan/itinerary.h"
#include "services/planner/plan/planner.h"
#include "tests/bench/bench_data.h"
#include "tests/support/example_skill.h"
#include "tests/support/skills.h"

namespace seek::bench {
namespace {

plan::PlanRequest tshix(int samples, std::uint64_t seed) {
  plan::PlanRequest request;
  plan::TshixOptions options;
  options.samples = samples;
  request.planner = options;
  request.seed = seed;
  return request;
}

// The paper's mean CPU times (Table II), s.
const std::map<int, double> kPaperSeconds = {
    {100, 13.8}, {200, 34.1}, {300, 61.9}, {400, 94.3}, {500, 135.6}};

void BM_PlanTshix2D(benchmark::State& state) {
  const int samples = static_cast<int>(state.range(0));
  std::uint64_t seed = 0;
  plan::SearchPlan plan;
  for (auto _ : state) {
    plan = plan::make_plan(testing::example_skill(), tshix(samples, ++seed));
    benchmark::DoNotOptimize(plan);
  }
  state.counters["waypoints"] = static_cast<double>(plan.t.size());
  state.counters["ergodic"] = plan.statistics.ergodic_metric;
  if (kPaperSeconds.count(samples)) {
    // paper seconds / our seconds, as a rate counter (paper seconds per iteration).
    state.counters["speedup_vs_paper_xmachine"] = benchmark::Counter(
        kPaperSeconds.at(samples), benchmark::Counter::kIsIterationInvariantRate);
  }
}
BENCHMARK(BM_PlanTshix2D)->Arg(100)->Arg(300)->Arg(500)->Arg(5000)->Unit(benchmark::kMillisecond);

void BM_PlanTshix3D(benchmark::State& state) {
  const int samples = static_cast<int>(state.range(0));
  const learn::Skill skill = testing::socket_skill();
  std::uint64_t seed = 0;
  plan::SearchPlan plan;
  for (auto _ : state) {
    plan = plan::make_plan(skill, tshix(samples, ++seed));
    benchmark::DoNotOptimize(plan);
  }
  state.counters["waypoints"] = static_cast<double>(plan.t.size());
  state.counters["ergodic"] = plan.statistics.ergodic_metric;
}
BENCHMARK(BM_PlanTshix3D)->Arg(600)->Unit(benchmark::kMillisecond);

// ---- search at a sweep width: coverage and optimal-effort ergodic, 2-D, default settings ----

// Arg: 0 coverage, 1 ergodic tracking the optimal effort, 2 plain ergodic (the reference), 3
// TSHIX at the sweep width. W = 1.9 mm (the peg's, services/sim/README.md).
void BM_PlanAtSweepWidth(benchmark::State& state) {
  plan::PlanRequest request;
  switch (state.range(0)) {
    case 0:
      request.planner = plan::CoverageOptions{};
      break;
    case 1: {
      plan::ErgodicOptions o;
      o.optimal_effort = true;
      request.planner = o;
      break;
    }
    case 2:
      request.planner = plan::ErgodicOptions{};
      break;
    default: {
      plan::TshixOptions o;
      o.at_sweep_width = true;
      request.planner = o;
    }
  }
  request.sweep_width = 0.0019;
  plan::SearchPlan plan;
  for (auto _ : state) {
    ++request.seed;
    plan = plan::make_plan(testing::example_skill(), request);
    benchmark::DoNotOptimize(plan);
  }
  state.counters["waypoints"] = static_cast<double>(plan.t.size());
  state.counters["covered_mass"] = plan.statistics.forecast.covered_mass;
  state.counters["path_mm"] = 1000 * plan.statistics.path_length;
}
BENCHMARK(BM_PlanAtSweepWidth)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// ---- coverage: the ergodic metric of TSHIX plans by sampling target and smoothing ----

// Args: samples, sampling (0 paper, 1 coverage-matched), smoothing window, arc-length resampling.
void BM_TshixCoverage(benchmark::State& state) {
  plan::PlanRequest request = tshix(static_cast<int>(state.range(0)), 0);
  auto& options = std::get<plan::TshixOptions>(request.planner);
  options.sampling =
      state.range(1) ? plan::SamplingTarget::kCoverageMatched : plan::SamplingTarget::kDistribution;
  options.smoothing_window = static_cast<int>(state.range(2));
  options.resample_by_arc_length = state.range(3) != 0;
  double metric = 0, length = 0;
  int plans = 0;
  for (auto _ : state) {
    // The mean over 10 seeds: one plan's metric varies with its samples.
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      request.seed = seed;
      const plan::SearchPlan plan = plan::make_plan(testing::example_skill(), request);
      metric += plan.statistics.ergodic_metric;
      length += plan.statistics.path_length;
      ++plans;
    }
  }
  state.counters["ergodic_mean"] = metric / plans;
  state.counters["path_m"] = length / plans;
  state.SetLabel(std::string(state.range(1) ? "rho^2" : "rho (paper)") + ", window " +
                 std::to_string(state.range(2)) + (state.range(3) ? ", arc-length" : ""));
}
BENCHMARK(BM_TshixCoverage)
    ->ArgsProduct({{100, 300, 600, 1200}, {0, 1}, {1, 5}, {0}})
    ->Args({300, 0, 9, 0})
    ->Args({300, 0, 5, 1})
    ->Args({300, 1, 5, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// ---- itinerary quality ----

struct Instance {
  Eigen::MatrixXd points;
  Eigen::VectorXd start;
  double bhh;             // Beardwood-Halton-Hammersley estimate of the optimal tour
  std::string reference;  // name in tsp_reference.txt
};

Instance instance(int which) {
  if (which == 0) {
    // Uniform in the unit square: L ~ 0.7124 sqrt(n A).
    return {uniform_points(500, 2, 500), Eigen::Vector2d(0.5, 0.5), 0.7124 * std::sqrt(500.0),
            "uniform500"};
  }
  // Standard normal: L ~ 0.7124 sqrt(n) int sqrt(rho) = 0.7124 sqrt(n) 2 sqrt(2 pi).
  return {gaussian_points(500, 2, 501), Eigen::Vector2d(0, 0),
          0.7124 * std::sqrt(500.0) * 2 * std::sqrt(2 * std::numbers::pi), "gaussian500"};
}

std::map<std::string, double> reference_values(const std::string& name) {
  std::map<std::string, double> out;
  std::ifstream in(std::string(SEEK_SOURCE_DIR) + "/tests/bench/reference/tsp_reference.txt");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first, key;
    double value;
    words >> first;
    if (first != name) continue;
    while (words >> key >> value) out[key] = value;
  }
  return out;
}

// The best of long runs of our own solver: 4 seeds x 200000 kicks (computed once).
double best_known(int which) {
  static std::map<int, double> cache;
  if (!cache.count(which)) {
    const Instance inst = instance(which);
    double best = 1e300;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      best = std::min(
          best, plan::shortest_open_itinerary(inst.points, inst.start,
                                              {.kicks = 200000, .kick_window = 50, .seed = seed})
                    .length);
    }
    cache[which] = best;
  }
  return cache[which];
}

void BM_ItineraryQuality(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const int kicks = static_cast<int>(state.range(1));
  const Instance inst = instance(which);
  plan::Itinerary itinerary;
  std::uint64_t seed = 0;
  double sum = 0;
  int runs = 0;
  for (auto _ : state) {
    itinerary =
        plan::shortest_open_itinerary(inst.points, inst.start, {.kicks = kicks, .seed = ++seed});
    sum += itinerary.length;
    ++runs;
  }
  const double mean = sum / runs;
  const double best = best_known(which);
  const auto reference = reference_values(inst.reference);
  state.counters["length"] = mean;
  state.counters["best_known"] = best;
  state.counters["excess_vs_best_pct"] = 100 * (mean / best - 1);
  state.counters["ratio_vs_bhh"] = mean / inst.bhh;
  if (reference.count("ga_length")) {
    state.counters["ga_length"] = reference.at("ga_length");
    state.counters["ga_over_ours"] = reference.at("ga_length") / mean;
    state.counters["speedup_vs_ga_same_machine"] = benchmark::Counter(
        reference.at("ga_seconds"), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["christofides_over_ours"] = reference.at("christofides_length") / mean;
  }
  state.SetLabel(inst.reference + (kicks == 0     ? " local search only"
                                   : kicks == 500 ? " default budget (n kicks)"
                                                  : ""));
}
BENCHMARK(BM_ItineraryQuality)
    ->Args({0, 0})
    ->Args({0, 500})
    ->Args({0, 4000})
    ->Args({1, 0})
    ->Args({1, 500})
    ->Args({1, 4000})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace seek::bench

BENCHMARK_MAIN();
