#include "services/planner/plan/ergodic.h"

#include <gtest/gtest.h>

#include "services/base/error.h"
#include "services/planner/plan/planner.h"
#include "tests/support/skills.h"

namespace seek::plan {
namespace {

ErgodicProblem problem_for(const learn::Skill& skill, double length, int steps = 0) {
  ErgodicProblemSetup setup;
  setup.length = length;
  setup.steps = steps;
  return ErgodicProblem(
      skill, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(skill.motion.size())), setup);
}

double path_length(const ErgodicProblem& problem, const Eigen::MatrixXd& y) {
  double length = 0;
  for (Eigen::Index i = 1; i < y.rows(); ++i) {
    length += (y.row(i) - y.row(i - 1)).transpose().cwiseProduct(problem.metres_per_unit()).norm();
  }
  return length;
}

TEST(Ergodic, GradientMatchesFiniteDifferences) {
  const ErgodicProblem problem = problem_for(testing::socket_skill(), 0.3, 60);
  Eigen::MatrixXd y = problem.smc();
  y.row(30) += Eigen::RowVector3d(0.01, -0.02, 0.015);  // off the bound, so every term is active
  Eigen::MatrixXd gradient;
  problem.cost_and_gradient(y, &gradient);
  for (int i : {1, 17, 30, 60}) {
    for (int a = 0; a < 3; ++a) {
      Eigen::MatrixXd up = y, down = y;
      up(i, a) += 1e-6;
      down(i, a) -= 1e-6;
      const double numeric = (problem.cost(up) - problem.cost(down)) / 2e-6;
      EXPECT_NEAR(gradient(i, a), numeric, 1e-6 * std::max(1.0, std::fabs(numeric)))
          << i << "," << a;
    }
  }
}

TEST(Ergodic, SmcMovesAtConstantSpeedAndBeatsTshixOfTheSameLength) {
  const learn::Skill skill = testing::planar_skill();
  const ErgodicProblem problem = problem_for(skill, 0.4);
  const Eigen::MatrixXd y = problem.smc();
  for (Eigen::Index i = 1; i < y.rows(); ++i) {
    const double step =
        (y.row(i) - y.row(i - 1)).transpose().cwiseProduct(problem.metres_per_unit()).norm();
    ASSERT_LE(step, problem.step_bound() * (1 + 1e-9));
  }
  PlanRequest tshix;
  tshix.planner = TshixOptions{};
  const SearchPlan reference = make_plan(skill, tshix);
  EXPECT_LT(problem.metric(y), reference.statistics.ergodic_metric);
}

TEST(Ergodic, SmcSurvivesAZeroGradient) {
  // One coefficient per dimension: only F_0 = 1, so B is zero everywhere; SMC keeps heading
  // and reflects off the box.
  ErgodicProblemSetup setup;
  setup.length = 1.0;
  setup.coefficients = 1;
  const ErgodicProblem problem(testing::planar_skill(), Eigen::Vector2d::Zero(), setup);
  const Eigen::MatrixXd y = problem.smc();
  EXPECT_TRUE(y.allFinite());
  EXPECT_GE(y.minCoeff(), 0.0);
  EXPECT_LE(y.maxCoeff(), 1.0);
}

class Optimisers : public ::testing::TestWithParam<int> {};

OptimisationResult optimise(int which, const ErgodicProblem& problem,
                            const Eigen::MatrixXd& initial, int iterations,
                            const CancellationCheck& cancelled = {}) {
  switch (which) {
    case 0:
      return optimise_pto(problem, initial, iterations, Integrator::kSingle, cancelled);
    case 1:
      return optimise_pto(problem, initial, iterations, Integrator::kDouble, cancelled);
    default:
      return optimise_direct(problem, initial, iterations, cancelled);
  }
}

TEST_P(Optimisers, DecreaseTheCostWithinTheBoxAndAreDeterministic) {
  const ErgodicProblem problem = problem_for(testing::planar_skill(), 0.4, 300);
  const Eigen::MatrixXd initial = problem.smc();
  const OptimisationResult a = optimise(GetParam(), problem, initial, 30);
  EXPECT_LE(a.final_cost, a.initial_cost);
  EXPECT_NEAR(a.initial_cost, problem.cost(initial), 1e-15);
  EXPECT_NEAR(a.final_cost, problem.cost(a.y), 1e-15);
  EXPECT_LT(problem.metric(a.y), problem.metric(initial));
  EXPECT_EQ(a.y.row(0), initial.row(0));
  // The barrier keeps it (nearly) inside the box.
  EXPECT_GT(a.y.minCoeff(), -0.02);
  EXPECT_LT(a.y.maxCoeff(), 1.02);
  const OptimisationResult b = optimise(GetParam(), problem, initial, 30);
  EXPECT_EQ(a.y, b.y);
}

TEST_P(Optimisers, NeverReturnWorseThanTheirStart) {
  // Start from an already optimised path: at best a little better, never worse.
  const ErgodicProblem problem = problem_for(testing::planar_skill(), 0.4, 300);
  const OptimisationResult first = optimise(2, problem, problem.smc(), 200);
  const OptimisationResult again = optimise(GetParam(), problem, first.y, 20);
  EXPECT_LE(again.final_cost, first.final_cost);
}

TEST_P(Optimisers, StopWhenCancelled) {
  const ErgodicProblem problem = problem_for(testing::planar_skill(), 0.4, 300);
  int calls = 0;
  const CancellationCheck cancel_soon = [&calls] { return ++calls > 3; };
  EXPECT_THROW(optimise(GetParam(), problem, problem.smc(), 1000, cancel_soon), CancelledError);
}

INSTANTIATE_TEST_SUITE_P(PtoSinglePtoDoubleDirect, Optimisers, ::testing::Values(0, 1, 2));

TEST(Ergodic, ThreeDimensionalPlansHaveTheRequestedLengthAndBeatSmc) {
  const learn::Skill skill = testing::socket_skill();
  const ErgodicProblem problem = problem_for(skill, 0.5, 400);
  const Eigen::MatrixXd smc = problem.smc();
  for (int which : {0, 2}) {
    const OptimisationResult result = optimise(which, problem, smc, 40);
    EXPECT_LT(problem.metric(result.y), problem.metric(smc)) << which;
    EXPECT_NEAR(path_length(problem, result.y), 0.5, 0.5 * 0.03) << which;
  }
}

TEST(Ergodic, PlansThroughThePlanner) {
  const learn::Skill skill = testing::planar_skill();
  for (ErgodicAlgorithm algorithm :
       {ErgodicAlgorithm::kSmc, ErgodicAlgorithm::kPto, ErgodicAlgorithm::kDirect}) {
    for (ErgodicInitialisation start :
         {ErgodicInitialisation::kSmc, ErgodicInitialisation::kTshix}) {
      PlanRequest request;
      ErgodicOptions options;
      options.algorithm = algorithm;
      options.initialisation = start;
      options.iterations = 20;
      request.planner = options;
      const SearchPlan plan = make_plan(skill, request);
      EXPECT_EQ(plan.pose.row(0), Eigen::RowVector2d::Zero());
      EXPECT_TRUE(plan.pose.allFinite());
      EXPECT_GT(plan.statistics.path_length, 0.1);
      EXPECT_LT(plan.statistics.ergodic_metric, 0.01);
    }
  }
}

TEST(Ergodic, RejectsSkillsWithTooManyMovingCoordinates) {
  learn::Skill skill = testing::planar_skill();
  skill.motion = {Channel::kX, Channel::kY, Channel::kZ, Channel::kRx, Channel::kRz};
  skill.exploration.mixture.components[0].mean = Eigen::VectorXd::Zero(5);
  skill.exploration.mixture.components[0].covariance = Eigen::MatrixXd::Identity(5, 5) * 1e-4;
  skill.dynamics = {};
  skill.wrench.clear();
  PlanRequest request;
  request.planner = ErgodicOptions{};
  try {
    make_plan(skill, request);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "ergodic");
  }
}

}  // namespace
}  // namespace seek::plan
