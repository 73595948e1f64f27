// The simulated cell's physics, on real MuJoCo. Every test also fails on any MuJoCo warning.

#include "services/sim/cell.h"

#include <gtest/gtest.h>

#include "services/planner/learn/fit_skill.h"
#include "services/sim/demonstrator.h"

namespace seek::sim {
namespace {

class CellTest : public ::testing::Test {
 protected:
  void TearDown() override {
    for (const auto& cell : cells_) EXPECT_EQ(cell->warnings(), 0) << "MuJoCo warned";
  }
  SimulationCell& make(SceneKind kind = SceneKind::kPeg, double joint_friction = 1.0) {
    SceneParameters p;
    p.kind = kind;
    p.tool.joint_friction = joint_friction;
    cells_.push_back(std::make_unique<SimulationCell>(build_scene(p)));
    return *cells_.back();
  }
  std::vector<std::unique_ptr<SimulationCell>> cells_;
};

ImpedanceTarget pressing(const ToolVector& at, double stiffness, double press) {
  ImpedanceTarget t;
  t.setpoint = at;
  t.stiffness = {stiffness, stiffness, 0.01, 20};
  t.damping_ratio = {0.7, 0.7, 0.7, 0.7};
  t.added_wrench = {0, 0, -press, 0};
  return t;
}

TEST_F(CellTest, AtRestNothingDrifts) {
  SimulationCell& cell = make();
  const ToolVector start(0.02, 0.01, 0.003, 0.1);
  cell.reset(start);
  ImpedanceTarget hold;
  hold.setpoint = start;
  hold.stiffness = {2000, 2000, 2000, 100};
  hold.damping_ratio = {0.8, 0.8, 0.8, 0.8};
  for (int i = 0; i < 2000; ++i) cell.step(hold, 0.001);
  EXPECT_LT((cell.pose() - start).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(CellTest, WithZeroStiffnessAndNoForceNothingMoves) {
  SimulationCell& cell = make();
  const ToolVector start(0.02, 0.01, 0.003, 0.0);
  cell.reset(start);
  for (int i = 0; i < 2000; ++i) cell.step(ImpedanceTarget{}, 0.001);
  EXPECT_LT((cell.pose() - start).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(CellTest, JointFrictionStopsAWeakSpring) {
  // 5 mm from the setpoint: 100 N/m pulls 0.5 N < 1 N of friction; 1000 N/m pulls 5 N.
  SimulationCell& cell = make(SceneKind::kPeg, 1.0);
  for (const auto& [stiffness, moves] : {std::pair{100.0, false}, std::pair{1000.0, true}}) {
    const ToolVector start(0.02, 0.0, 0.003, 0.0);
    cell.reset(start);
    ImpedanceTarget spring;
    spring.setpoint = start + ToolVector(0.005, 0, 0, 0);
    spring.stiffness = {stiffness, 0, 0, 0};
    spring.damping_ratio = {0.7, 0, 0, 0};
    for (int i = 0; i < 1000; ++i) cell.step(spring, 0.001);
    const double moved = cell.pose()[0] - start[0];
    if (moves) {
      EXPECT_GT(moved, 0.003) << stiffness;
    } else {
      EXPECT_LT(std::abs(moved), 5e-5) << stiffness;  // soft friction creeps microns, no more
    }
  }
}

TEST_F(CellTest, TheWristReadingBalancesThePressingForce) {
  SimulationCell& cell = make();
  const ToolVector start(0.015, 0.0, 0.0005, 0.0);  // on the surface, away from the hole
  cell.reset(start);
  for (int i = 0; i < 1000; ++i) cell.step(pressing(start, 500, 12.0), 0.001);
  const Eigen::Matrix<double, 6, 1> w = cell.contact_wrench();
  EXPECT_NEAR(w[2], 12.0, 0.05);  // the surface pushes back up
  EXPECT_NEAR(w[0], 0.0, 0.05);
  EXPECT_NEAR(cell.pose()[2], 0.0, 1e-4);
}

TEST_F(CellTest, APegPressedOverTheHoleInsertsAndTenMillimetresOffItDoesNot) {
  SimulationCell& cell = make();
  const double depth = cell.scene().insertion_depth;
  for (const auto& [offset, inserts] : {std::pair{0.0015, true}, std::pair{0.010, false}}) {
    const ToolVector start(offset, 0.0, 0.0005, 0.0);
    cell.reset(start);
    for (int i = 0; i < 1000; ++i) cell.step(pressing(start, 300, 10.0), 0.001);
    EXPECT_EQ(-cell.pose()[2] >= depth, inserts) << offset;
  }
}

TEST_F(CellTest, ThePlugNeedsPositionAndAngle) {
  SimulationCell& cell = make(SceneKind::kSocket);
  const double depth = cell.scene().insertion_depth;
  for (const auto& [rz, inserts] : {std::pair{0.0, true}, std::pair{0.25, false}}) {
    const ToolVector start(0.0, 0.0, 0.0005, rz);
    cell.reset(start);
    for (int i = 0; i < 1000; ++i) cell.step(pressing(start, 300, 10.0), 0.001);
    EXPECT_EQ(-cell.pose()[2] >= depth, inserts) << rz;
  }
}

TEST_F(CellTest, TheDemonstratorsRecordingsFitASkill) {
  SimulationCell& cell = make();
  TeacherOptions teacher;
  teacher.max_time = 60;
  std::vector<Demonstration> demos;
  for (int i = 0; i < 2; ++i) {
    DemonstrationResult r =
        demonstrate(cell, ToolVector(0.02 * (i ? -1 : 1), 0.008, 0.0005, 0), false, teacher, 5 + i);
    EXPECT_TRUE(r.inserted);
    r.demonstration.name = "teacher" + std::to_string(i);
    demos.push_back(std::move(r.demonstration));
  }
  learn::FitOptions options;
  options.motion = {Channel::kX, Channel::kY};
  options.wrench = {Channel::kFx, Channel::kFy};
  const learn::Skill skill = learn::fit_skill(demos, options);
  // The search spans centimetres; friction shows up as a wrench along the motion.
  EXPECT_GT(std::sqrt(skill.exploration.mixture.components[0].covariance(0, 0)), 0.003);
  const learn::GaussianMixtureRegression dynamics(skill.dynamics.joint, 2);
  EXPECT_GT(dynamics.mean(Eigen::Vector2d(0.01, 0))[0], 0.3);
}

}  // namespace
}  // namespace seek::sim
