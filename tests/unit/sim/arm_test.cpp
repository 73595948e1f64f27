// The joints seek-sim reports are an LWR4+'s holding the cell's tool: forward kinematics of
// them puts the flange over the tool, upright and turned as the tool is turned.

#include "services/sim/arm.h"

#include <gtest/gtest.h>

namespace seek::sim {
namespace {

Eigen::Vector3d flange_above(const Eigen::Vector4d& pose, const ArmMount& mount = {}) {
  return mount.origin + pose.head<3>() + Eigen::Vector3d(0, 0, mount.tool_length);
}

TEST(ReportedArm, ItsJointsHoldTheFlangeOverTheTool) {
  ReportedArm arm;
  for (const Eigen::Vector4d& pose :
       {Eigen::Vector4d(0, 0, 0.0005, 0), Eigen::Vector4d(0.003, -0.002, 0.001, 0.2),
        Eigen::Vector4d(0.02, 0.03, 0.05, -0.6)}) {
    const Eigen::Isometry3d f = kinematics::flange_pose(arm.follow(pose));
    EXPECT_LT((f.translation() - flange_above(pose)).norm(), 1e-6);
    EXPECT_NEAR(f.linear()(2, 2), -1, 1e-6);  // upright: the flange points down
  }
}

// Turning the tool turns the flange about the vertical by as much.
TEST(ReportedArm, TurningTheToolTurnsTheFlangeAboutTheVertical) {
  ReportedArm arm;
  const Eigen::Matrix3d at_zero = kinematics::flange_pose(arm.follow({0, 0, 0, 0})).linear();
  const Eigen::Matrix3d turned = kinematics::flange_pose(arm.follow({0, 0, 0, 0.3})).linear();
  const Eigen::AngleAxisd between(turned * at_zero.transpose());
  EXPECT_NEAR(between.angle(), 0.3, 1e-5);
  EXPECT_NEAR(between.axis().z(), 1, 1e-5);
}

// A period's motion (1 mm) is followed exactly, from the last period's joints.
TEST(ReportedArm, FollowsAPeriodsMotionExactly) {
  ReportedArm arm;
  arm.follow({0, 0, 0, 0});
  const Eigen::Vector4d next(0.001, 0, 0, 0);
  EXPECT_LT((kinematics::flange_pose(arm.follow(next)).translation() - flange_above(next)).norm(),
            1e-9);
}

}  // namespace
}  // namespace seek::sim
