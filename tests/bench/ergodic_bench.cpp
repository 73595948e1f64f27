// Ergodic planning: SMC, PTO and direct in 2-D (K = 10) and 3-D (K = 8), each for a path as
// long as a TSHIX plan (300 points in 2-D, 600 in 3-D, as in the paper), and the ergodic metric
// of all of them side by side with TSHIX at equal length.

#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "services/planner/plan/ergodic.h"
#include "services/planner/plan/paths.h"
#include "services/planner/plan/planner.h"
#include "tests/support/example_skill.h"
#include "tests/support/skills.h"

namespace seek::bench {
namespace {

const learn::Skill& socket() {
  static const learn::Skill skill = testing::socket_skill();
  return skill;
}

const learn::Skill& skill_for(int dimension) {
  return dimension == 2 ? testing::example_skill() : socket();
}

// The problem for a path as long as the TSHIX plan of `samples` points (seed 1).
plan::ErgodicProblem problem(int dimension, int samples) {
  const learn::Skill& skill = skill_for(dimension);
  const Eigen::VectorXd start = Eigen::VectorXd::Zero(dimension);
  plan::ErgodicProblemSetup setup;
  setup.length = plan::reference_tshix_length(skill, samples, start, 1);
  return plan::ErgodicProblem(skill, start, setup);
}

// Args: dimension, algorithm (0 SMC, 1 PTO, 2 direct), iterations.
void BM_Ergodic(benchmark::State& state) {
  const int dimension = static_cast<int>(state.range(0));
  const int algorithm = static_cast<int>(state.range(1));
  const int iterations = static_cast<int>(state.range(2));
  const plan::ErgodicProblem p = problem(dimension, dimension == 2 ? 300 : 600);
  Eigen::MatrixXd y;
  for (auto _ : state) {
    y = p.smc();
    if (algorithm == 1) y = plan::optimise_pto(p, y, iterations).y;
    if (algorithm == 2) y = plan::optimise_direct(p, y, iterations).y;
    benchmark::DoNotOptimize(y);
  }
  state.counters["metric"] = p.metric(y);
  state.counters["steps"] = p.steps();
  state.counters["K"] = p.basis().per_dimension();
  state.SetLabel(std::string(algorithm == 0   ? "smc"
                             : algorithm == 1 ? "pto"
                                              : "direct") +
                 (algorithm == 0 ? "" : " (from smc)"));
}
BENCHMARK(BM_Ergodic)
    ->Args({2, 0, 0})
    ->Args({2, 1, 100})
    ->Args({2, 2, 100})
    ->Args({3, 0, 0})
    ->Args({3, 1, 100})
    ->Args({3, 2, 100})
    ->Unit(benchmark::kMillisecond);

// The ergodic metric at equal length: TSHIX (mean over 5 seeds) against SMC, PTO and direct.
// Args: dimension, samples.
void BM_MetricAtEqualLength(benchmark::State& state) {
  const int dimension = static_cast<int>(state.range(0));
  const int samples = static_cast<int>(state.range(1));
  const learn::Skill& skill = skill_for(dimension);
  double tshix = 0, smc = 0, pto = 0, direct = 0;
  for (auto _ : state) {
    tshix = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      plan::PlanRequest request;
      plan::TshixOptions options;
      options.samples = samples;
      request.planner = options;
      request.seed = seed;
      tshix += plan::make_plan(skill, request).statistics.ergodic_metric / 5;
    }
    const plan::ErgodicProblem p = problem(dimension, samples);
    const Eigen::MatrixXd start = p.smc();
    smc = p.metric(start);
    pto = p.metric(plan::optimise_pto(p, start, 100).y);
    direct = p.metric(plan::optimise_direct(p, start, 100).y);
  }
  state.counters["tshix"] = tshix;
  state.counters["smc"] = smc;
  state.counters["pto"] = pto;
  state.counters["direct"] = direct;
}
BENCHMARK(BM_MetricAtEqualLength)
    ->ArgsProduct({{2}, {100, 200, 300, 400, 500, 600}})
    ->Args({3, 600})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace seek::bench

BENCHMARK_MAIN();
