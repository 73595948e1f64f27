#pragma once
// A tool path walked through the LWR4+'s kinematics before the arm runs it: from the joints
// measured at its start, each waypoint's flange pose is solved for (damped least squares, so
// the minimum-norm joint motion), and the first waypoint where a joint comes within a margin of
// its range, a joint would move faster than its axis can, the arm comes near a singularity, or
// the pose cannot be reached, is named.
//
// The path is seek's: the tool upright, moving in x, y, z and turning about z (base axes), its
// centre on the flange's axis, so the flange moves as the tool does and no tool length enters.
// What the walk cannot know is the KRC's null-space behaviour: a real arm's elbow may drift
// differently from the minimum-norm motion (the dry run shows where it went).

#include <Eigen/Core>
#include <numbers>
#include <string>

#include "services/kinematics/lwr4.h"

namespace seek::kinematics {

struct PathLimits {
  double joint_margin = 5 * std::numbers::pi / 180;  // rad kept from each joint's range
  double speed_share = 1.0;                          // of each axis's speed a step may need
  double singular_margin = 0.05;  // m/rad: singular_margin() below this is refused
  double reach = 1e-4;            // m (and rad) a waypoint's pose may be missed by
};

enum class PathLimit { kNone, kJointRange, kJointSpeed, kSingularity, kUnreachable };
const char* to_string(PathLimit limit);

struct PathVerdict {
  PathLimit limit = PathLimit::kNone;
  Eigen::Index waypoint = 0;
  int joint = -1;    // 0..6 (A1..A7) for a joint's limit
  double value = 0;  // the joint's angle (rad) or speed (rad/s), the margin (m/rad), the miss (m)
  double bound = 0;  // the limit's
  // Over the path walked (to the refusal, if any): how close any joint came to its range (rad
  // left), and the least singular margin (m/rad).
  double least_range_left = 0;
  double least_singular_margin = 0;
  Joints end = Joints::Zero();  // the joints at the last waypoint walked
};

using JointPath = Eigen::Matrix<double, Eigen::Dynamic, kJoints, Eigen::RowMajor>;

// `targets` are the tool poses (x, y, z, rz rows, the base frame), reached at times `t` (s);
// `start` is the tool pose measured with `joints`. The first target may be away from the
// start (the walk gets there without a speed check); every later step is checked. `walked`,
// if given, gets the joints at each waypoint walked (up to the refusal).
PathVerdict check_path(
    const Joints& joints, const Eigen::Vector4d& start, const Eigen::VectorXd& t,
    const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>>& targets,
    const PathLimits& limits = {}, JointPath* walked = nullptr);

// The verdict in words, for logs and figures: "walked: 27 deg of joint range left at least,
// singular margin 0.20 m/rad" or "refused at waypoint 288: joint range of A7 (-2.88 past
// -2.88)".
std::string describe(const PathVerdict& verdict);

}  // namespace seek::kinematics
