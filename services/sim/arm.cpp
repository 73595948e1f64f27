#include "services/sim/arm.h"

#include <numbers>

namespace seek::sim {
namespace {

kinematics::Joints home() {
  constexpr double deg = std::numbers::pi / 180;
  kinematics::Joints q;
  q << 0, -30 * deg, 0, 90 * deg, 0, -60 * deg, 0;
  return q;
}

}  // namespace

ReportedArm::ReportedArm(ArmMount mount)
    : mount_(mount), upright_(kinematics::flange_pose(home()).linear()), q_(home()) {}

const kinematics::Joints& ReportedArm::follow(const Eigen::Vector4d& pose) {
  Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();
  flange.translation() = mount_.origin + pose.head<3>() + Eigen::Vector3d(0, 0, mount_.tool_length);
  flange.linear() = Eigen::AngleAxisd(pose[3], Eigen::Vector3d::UnitZ()).matrix() * upright_;
  // A period's motion is small: a step or two. A teleported tool (a new trial's start) may need
  // more; the first pose as many as it takes.
  kinematics::solve(flange, q_, settled_ ? 20 : 200);
  settled_ = true;
  return q_;
}

}  // namespace seek::sim
