// The LWR4+'s kinematics against what can be worked out by hand, and the path walk's limits,
// each one met by a path made to meet it.

#include "services/kinematics/lwr4.h"

#include <gtest/gtest.h>

#include <numbers>

#include "services/kinematics/path_check.h"

namespace seek::kinematics {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

using Path = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

// The cell's home posture (services/sim/arm.h): elbow up, the flange pointing down.
Joints home() {
  Joints q;
  q << 0, -30 * kDeg, 0, 90 * kDeg, 0, -60 * kDeg, 0;
  return q;
}

TEST(Lwr4, StraightUpTheFlangeIsTheLinksLengthsAboveTheBase) {
  const Eigen::Isometry3d f = flange_pose(Joints::Zero());
  EXPECT_NEAR(f.translation().x(), 0, 1e-12);
  EXPECT_NEAR(f.translation().y(), 0, 1e-12);
  EXPECT_NEAR(f.translation().z(), 0.3105 + 0.4 + 0.39 + 0.078, 1e-12);
  EXPECT_TRUE(f.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

// A1 turns the whole arm about the base's z; A4 alone bends it at the elbow, 0.4 m up from A2.
TEST(Lwr4, TheFirstJointTurnsTheArmAboutTheBasesVertical) {
  Joints q = home();
  const Eigen::Vector3d before = flange_pose(q).translation();
  q[0] = 90 * kDeg;
  const Eigen::Vector3d after = flange_pose(q).translation();
  EXPECT_NEAR(after.x(), -before.y(), 1e-12);
  EXPECT_NEAR(after.y(), before.x(), 1e-12);
  EXPECT_NEAR(after.z(), before.z(), 1e-12);
}

TEST(Lwr4, HomeHoldsTheFlangeDownAboutHalfAMetreOut) {
  const Eigen::Isometry3d f = flange_pose(home());
  EXPECT_NEAR(f.linear()(2, 2), -1, 1e-12);  // its z axis down
  EXPECT_NEAR(f.translation().x(), 0.5377, 1e-3);
  EXPECT_NEAR(f.translation().y(), 0, 1e-12);
  EXPECT_NEAR(f.translation().z(), 0.3839, 1e-3);
}

TEST(Lwr4, TheJacobianIsTheFlangesMotionPerJoint) {
  Joints q;
  q << 0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.1;
  const Jacobian j = jacobian(q);
  for (int i = 0; i < kJoints; ++i) {
    Joints dq = q;
    dq[i] += 1e-7;
    const Eigen::Matrix<double, 6, 1> numeric = pose_error(flange_pose(dq), flange_pose(q)) / 1e-7;
    EXPECT_LT((numeric - j.col(i)).cwiseAbs().maxCoeff(), 1e-5) << "joint " << i;
  }
}

// Straight up, the arm is stretched (A4 = 0): it cannot move the flange up, and the margin is 0.
TEST(Lwr4, TheStretchedArmHasNoSingularMarginAndHomeHasSome) {
  EXPECT_LT(singular_margin(jacobian(Joints::Zero())), 1e-9);
  EXPECT_GT(singular_margin(jacobian(home())), 0.15);
}

TEST(Lwr4, SolveReachesAPoseNearTheLastAndSaysSo) {
  Joints q = home();
  Eigen::Isometry3d target = flange_pose(q);
  target.translation() += Eigen::Vector3d(0.03, -0.02, 0.05);
  target.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).matrix() * target.linear();
  const Reach r = solve(target, q, 50);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(pose_error(target, flange_pose(q)).norm(), 1e-5);
}

TEST(Lwr4, SolveSaysWhenAPoseIsOutOfReach) {
  Joints q = home();
  Eigen::Isometry3d target = flange_pose(q);
  target.translation() = Eigen::Vector3d(1.5, 0, 0.3);  // past the 0.79 m from A2 to the wrist
  const Reach r = solve(target, q, 200);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.position_error, 0.3);
}

// A path of n waypoints, dt apart, from the home tool pose (0.54, 0, 0.26, 0) by `step` each.
struct Walk {
  Eigen::VectorXd t;
  Path targets;
};
Walk walk(Eigen::Index n, double dt, const Eigen::Vector4d& step) {
  Walk w{Eigen::VectorXd::LinSpaced(n, 0, dt * static_cast<double>(n - 1)), Path(n, 4)};
  for (Eigen::Index i = 0; i < n; ++i)
    w.targets.row(i) =
        (Eigen::Vector4d(0.54, 0, 0.26, 0) + static_cast<double>(i) * step).transpose();
  return w;
}
const Eigen::Vector4d kStart(0.54, 0, 0.26, 0);

TEST(PathCheck, ASearchAFewCentimetresAcrossPassesWithItsMargins) {
  Walk w = walk(2001, 0.01, Eigen::Vector4d::Zero());
  for (Eigen::Index i = 0; i < w.targets.rows(); ++i) {
    const double s = w.t[i];
    w.targets.row(i) += Eigen::RowVector4d(0.02 * std::sin(s), 0.02 * std::sin(0.7 * s), 0,
                                           0.5 * std::sin(0.3 * s));
  }
  const PathVerdict v = check_path(home(), kStart, w.t, w.targets);
  EXPECT_EQ(v.limit, PathLimit::kNone) << to_string(v.limit) << " at " << v.waypoint;
  EXPECT_GT(v.least_range_left, 20 * kDeg);
  EXPECT_GT(v.least_singular_margin, 0.15);
}

// Turning the upright tool about z turns A7 the other way (the flange points down), and A1,
// A3 and A5 a little with it (the minimum-norm motion shares the turn): 3.5 rad of turn takes
// A7 past its 170 deg less the 5 deg margin. The refusal names the first waypoint past it.
TEST(PathCheck, TurningTheToolPastTheLastJointsRangeIsRefusedAtTheFirstWaypointPastIt) {
  const Walk w = walk(351, 0.01, Eigen::Vector4d(0, 0, 0, 0.01));
  const PathVerdict v = check_path(home(), kStart, w.t, w.targets);
  EXPECT_EQ(v.limit, PathLimit::kJointRange);
  EXPECT_EQ(v.joint, 6);
  EXPECT_DOUBLE_EQ(v.bound, -165 * kDeg);
  EXPECT_LE(v.value, v.bound);
  EXPECT_GT(w.targets(v.waypoint, 3), 165 * kDeg);  // the other joints took some of the turn
  const PathVerdict before =
      check_path(home(), kStart, w.t.head(v.waypoint), w.targets.topRows(v.waypoint));
  EXPECT_EQ(before.limit, PathLimit::kNone);
  EXPECT_LT(before.least_range_left, 6 * kDeg);  // a step of A7 short of it
}

TEST(PathCheck, AWiderMarginIsMetEarlier) {
  const Walk w = walk(351, 0.01, Eigen::Vector4d(0, 0, 0, 0.01));
  const PathVerdict at_5 = check_path(home(), kStart, w.t, w.targets);
  const PathVerdict at_20 = check_path(home(), kStart, w.t, w.targets, {.joint_margin = 20 * kDeg});
  EXPECT_EQ(at_20.limit, PathLimit::kJointRange);
  EXPECT_DOUBLE_EQ(at_20.bound, -150 * kDeg);
  EXPECT_LT(at_20.waypoint, at_5.waypoint - 20);
}

// 0.05 rad per 10 ms about z is 5 rad/s of tool turn; A7 takes most of it, past its 184 deg/s
// (3.2 rad/s).
TEST(PathCheck, AStepFasterThanAnAxisCanTurnIsRefused) {
  const Walk w = walk(20, 0.01, Eigen::Vector4d(0, 0, 0, 0.05));
  const PathVerdict v = check_path(home(), kStart, w.t, w.targets);
  EXPECT_EQ(v.limit, PathLimit::kJointSpeed);
  EXPECT_EQ(v.joint, 6);
  EXPECT_EQ(v.waypoint, 1);
  EXPECT_GT(v.value, 4);
  EXPECT_LT(v.value, 5);
  EXPECT_NEAR(v.bound, 184 * kDeg, 1e-12);
}

// Straight out along x the arm stretches: the margin falls to the limit before the reach ends.
TEST(PathCheck, ReachingOutTowardsTheStretchedArmIsRefusedAtTheSingularMargin) {
  const Walk w = walk(4001, 0.01, Eigen::Vector4d(0.0001, 0, 0, 0));
  const PathVerdict v = check_path(home(), kStart, w.t, w.targets);
  EXPECT_EQ(v.limit, PathLimit::kSingularity);
  EXPECT_LT(v.value, 0.05);
  EXPECT_GT(w.targets(v.waypoint, 0), 0.7);
}

TEST(PathCheck, APoseOutOfReachIsRefusedAsUnreachable) {
  Walk w = walk(2, 0.01, Eigen::Vector4d::Zero());
  w.targets(0, 0) = 1.6;
  const PathVerdict v = check_path(home(), kStart, w.t, w.targets, {.singular_margin = 0});
  EXPECT_EQ(v.limit, PathLimit::kUnreachable);
  EXPECT_EQ(v.waypoint, 0);
}

}  // namespace
}  // namespace seek::kinematics
