// The laws of fleet learning, timed: a refinement over many found positions (learn/refine.h),
// one that folds in misses (their likelihoods on the quadrature, then EM), and the Bayesian
// continuation's posterior after a TSHIX-300 plan (plan/continuation.h), then the plan of that
// posterior - the work a continuation waits for while the robot holds.

#include <benchmark/benchmark.h>

#include "services/base/files.h"
#include "services/base/random.h"
#include "services/planner/learn/refine.h"
#include "services/planner/plan/continuation.h"
#include "services/planner/plan/planner.h"
#include "tests/support/example_skill.h"

namespace seek::bench {
namespace {

void BM_RefineExploration(benchmark::State& state) {
  const learn::Skill skill = testing::example_skill();
  const auto n = static_cast<Eigen::Index>(state.range(0));
  Random random(5);
  Eigen::MatrixXd found(n, 2);
  for (Eigen::Index i = 0; i < n; ++i)
    found.row(i) << 0.004 + 0.003 * random.normal(), -0.002 + 0.003 * random.normal();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        learn::refine_exploration(skill.exploration.mixture, found, {true, true}, {}));
  }
}
BENCHMARK(BM_RefineExploration)->Arg(100)->Arg(10000)->Unit(benchmark::kMicrosecond);

// P(b, v) from the committed catch map, at seek-agent's 10 N, 300 N/m, feed-forward on.
plan::DetectionModel catch_map() {
  const std::string file = std::string(SEEK_SOURCE_DIR) + "/docs/figures/catch-map.csv";
  return plan::DetectionModel::from_catch_map(read_text_file(file), file, 10, 300, true);
}

void BM_ContinuationPosterior(benchmark::State& state) {
  const learn::Skill skill = testing::example_skill();
  plan::PlanRequest request;
  request.planner = plan::TshixOptions{};
  request.seed = 3;
  const plan::SearchPlan first = plan::make_plan(skill, request);
  const plan::DetectionModel detection = catch_map();
  plan::PosteriorGridOptions grid;
  grid.cells = static_cast<int>(state.range(0));
  plan::Posterior posterior;
  for (auto _ : state) {
    posterior = plan::non_detection_posterior(skill, skill.exploration.mixture,
                                              {{first.t, first.pose}}, detection, grid);
    benchmark::DoNotOptimize(posterior);
  }
  state.counters["waypoints"] = static_cast<double>(first.t.size());
  state.counters["p_found_by_the_plan"] = posterior.found_probability;
}
BENCHMARK(BM_ContinuationPosterior)->Arg(24)->Arg(48)->Arg(96)->Unit(benchmark::kMillisecond);

// A refinement from 20 found positions and range(0) misses, each a TSHIX-300 plan of its own
// seed: the likelihoods on RefineSkill's quadrature (what it computes per miss), then the EM.
void BM_RefineWithMisses(benchmark::State& state) {
  const learn::Skill skill = testing::example_skill();
  const auto misses = static_cast<int>(state.range(0));
  std::vector<std::vector<plan::TravelledPath>> travelled;
  for (int j = 0; j < misses; ++j) {
    plan::PlanRequest request;
    request.planner = plan::TshixOptions{};
    request.seed = static_cast<std::uint64_t>(100 + j);
    const plan::SearchPlan p = plan::make_plan(skill, request);
    travelled.push_back({{p.t, p.pose}});
  }
  Random random(5);
  Eigen::MatrixXd found(20, 2);
  for (Eigen::Index i = 0; i < found.rows(); ++i)
    found.row(i) << 0.004 + 0.003 * random.normal(), -0.002 + 0.003 * random.normal();
  std::vector<int> found_before(static_cast<std::size_t>(misses));
  for (int j = 0; j < misses; ++j) found_before[static_cast<std::size_t>(j)] = 20 * j / misses;
  const plan::DetectionModel detection = catch_map();
  int iterations = 0;
  for (auto _ : state) {
    const learn::MissEvidence evidence =
        plan::miss_evidence(skill, skill.exploration.mixture, travelled, found_before, detection,
                            plan::kMissQuadrature);
    const learn::RefinedExploration r =
        learn::refine_exploration(skill.exploration.mixture, found, {true, true}, {}, evidence);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["em_iterations"] = iterations;
}
BENCHMARK(BM_RefineWithMisses)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_PlanOfThePosterior(benchmark::State& state) {
  const learn::Skill skill = testing::example_skill();
  plan::PlanRequest request;
  request.planner = plan::TshixOptions{};
  request.seed = 3;
  const plan::SearchPlan first = plan::make_plan(skill, request);
  request.density.kind = plan::SearchDensity::Kind::kGrid;
  request.density.grid = plan::non_detection_posterior(skill, skill.exploration.mixture,
                                                       {{first.t, first.pose}}, catch_map())
                             .grid;
  std::uint64_t seed = 10;
  for (auto _ : state) {
    request.seed = ++seed;
    benchmark::DoNotOptimize(plan::make_plan(skill, request));
  }
}
BENCHMARK(BM_PlanOfThePosterior)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace seek::bench

BENCHMARK_MAIN();
