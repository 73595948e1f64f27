#include "robot_agent/control/trajectory.h"

#include <gtest/gtest.h>

#include <vector>

namespace seek::control {
namespace {

ExecutablePlan line(double length, double duration) {
  Eigen::VectorXd t(2);
  t << 0, duration;
  ExecutablePlan::Matrix pose = ExecutablePlan::Matrix::Zero(2, 4);
  pose(1, 0) = length;
  ExecutablePlan::Matrix wrench = ExecutablePlan::Matrix::Zero(2, 4);
  wrench(0, 0) = 1;
  wrench(1, 0) = 3;
  return ExecutablePlan(t, pose, wrench, false);
}

// A path round a square with a point inside, an edge's midpoint and a repeated corner: the
// hull is the four corners, by waypoint index; the fastest step is the 2 cm one.
TEST(Trajectory, ThePreflightsHullIsTheOutermostWaypointsAndTheFastestStepIsFound) {
  const double xy[][2] = {{0, 0},        {0.005, 0.005}, {0.01, 0}, {0.01, 0.01},
                          {0.005, 0.01}, {0, 0.01},      {0, 0.01}, {0.02, 0.01}};
  const Eigen::Index n = 8;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0, 7);
  ExecutablePlan::Matrix pose = ExecutablePlan::Matrix::Zero(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    pose(i, 0) = xy[i][0];
    pose(i, 1) = xy[i][1];
  }
  const ExecutablePlan plan(t, pose, ExecutablePlan::Matrix::Zero(n, 4), false);
  std::vector<Eigen::Index> corners;
  for (Eigen::Index i : plan.hull()) corners.push_back(i);
  // (0,0), (0.01,0), (0,0.01) once, (0.02,0.01); (0.01,0.01) lies on the top edge.
  EXPECT_EQ(corners, (std::vector<Eigen::Index>{0, 2, 5, 7}));
  EXPECT_NEAR(plan.max_speed(), 0.02, 1e-12);
  EXPECT_EQ(plan.fastest_waypoint(), 7);
}

TEST(Trajectory, HermiteBetweenTwoRestingWaypoints) {
  const ExecutablePlan plan = line(0.01, 2.0);
  Eigen::Index cursor = 0;
  // Zero tangents at both ends: s(1/2) = half way, with 1.5 times the mean speed.
  const ExecutablePlan::Sample mid = plan.sample(1.0, cursor);
  EXPECT_NEAR(mid.pose[0], 0.005, 1e-15);
  EXPECT_NEAR(mid.velocity[0], 1.5 * 0.01 / 2.0, 1e-15);
  EXPECT_NEAR(mid.wrench[0], 2.0, 1e-15);  // linear in the wrench
  // h00 etc. at s = 1/4: x = 0.01 * (3 s^2 - 2 s^3) = 0.01 * 0.15625.
  EXPECT_NEAR(plan.sample(0.5, cursor).pose[0], 0.0015625, 1e-15);
  EXPECT_EQ(plan.sample(-1, cursor).pose[0], 0.0);
  EXPECT_EQ(plan.sample(5, cursor).pose[0], 0.01);
  EXPECT_EQ(plan.sample(5, cursor).velocity[0], 0.0);
}

TEST(Trajectory, ContinuousInPositionAndVelocityAcrossWaypoints) {
  Eigen::VectorXd t(4);
  t << 0, 1, 2.5, 3;
  ExecutablePlan::Matrix pose(4, 4);
  pose << 0, 0, 0, 0, 1, 2, 0, 0.1, 3, 1, 0, 0.2, 2, 0, 0, 0;
  const ExecutablePlan plan(t, pose, ExecutablePlan::Matrix::Zero(4, 4), true);
  Eigen::Index cursor = 0;
  for (double at : {1.0, 2.5}) {
    const auto before = plan.sample(at - 1e-9, cursor);
    const auto after = plan.sample(at + 1e-9, cursor);
    EXPECT_LT((before.pose - after.pose).norm(), 1e-8);
    EXPECT_LT((before.velocity - after.velocity).norm(), 1e-6);
  }
  // The tangent at waypoint 1 is the central difference (3 - 0) / 2.5 in x.
  EXPECT_NEAR(plan.sample(1.0, cursor).velocity[0], 3.0 / 2.5, 1e-12);
  EXPECT_EQ(plan.sample(1.0, cursor).pose, pose.row(1).transpose());
}

}  // namespace
}  // namespace seek::control
