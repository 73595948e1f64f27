// The arm's kinematics where seek spends them: seek-agent walking a whole TSHIX plan through
// the LWR4+ before it runs (off the real-time thread, while the robot holds), and seek-sim
// reporting the joints for its tool pose every period (in its tick).

#include <benchmark/benchmark.h>

#include "services/kinematics/path_check.h"
#include "services/planner/plan/planner.h"
#include "services/sim/arm.h"
#include "tests/support/example_skill.h"

namespace seek::bench {
namespace {

using Path = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

const Eigen::Vector4d kHome(0, 0, 0.0005, 0);  // the cell's start, 0.5 mm above the part

void BM_WalkATshixPlanThroughTheArm(benchmark::State& state) {
  plan::PlanRequest request;
  plan::TshixOptions options;
  options.samples = static_cast<int>(state.range(0));
  request.planner = options;
  request.seed = 1;
  const plan::SearchPlan plan = plan::make_plan(testing::example_skill(), request);
  Path targets = Path::Zero(plan.t.size(), 4);
  for (Eigen::Index i = 0; i < plan.t.size(); ++i) {
    targets.row(i) = kHome.transpose();
    targets(i, 0) += plan.pose(i, 0);
    targets(i, 1) += plan.pose(i, 1);
  }
  sim::ReportedArm arm;
  const kinematics::Joints joints = arm.follow(kHome);
  kinematics::PathVerdict verdict;
  for (auto _ : state) {
    verdict = kinematics::check_path(joints, kHome, plan.t, targets);
    benchmark::DoNotOptimize(verdict);
  }
  state.counters["waypoints"] = static_cast<double>(plan.t.size());
  state.counters["plan_s"] = plan.t[plan.t.size() - 1];
  state.counters["passed"] = verdict.limit == kinematics::PathLimit::kNone ? 1 : 0;
}
BENCHMARK(BM_WalkATshixPlanThroughTheArm)->Arg(100)->Arg(300)->Unit(benchmark::kMillisecond);

// One period of seek-sim's report: the tool moving 0.1 mm and turning 1 mrad per period.
void BM_ReportedArmFollowsAPeriod(benchmark::State& state) {
  sim::ReportedArm arm;
  Eigen::Vector4d pose = kHome;
  double step = 1;
  for (auto _ : state) {
    pose += step * Eigen::Vector4d(0.0001, 0.00005, 0, 0.001);
    if (std::abs(pose[0]) > 0.02) step = -step;
    benchmark::DoNotOptimize(arm.follow(pose));
  }
}
BENCHMARK(BM_ReportedArmFollowsAPeriod)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace seek::bench

BENCHMARK_MAIN();
