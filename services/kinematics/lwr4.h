#pragma once
// The KUKA LWR4+ arm: forward kinematics, the geometric Jacobian and damped least-squares
// inverse kinematics from its published standard Denavit-Hartenberg parameters, with its joint
// ranges and axis speeds. All a = 0 and zero offsets; q = 0 is the arm straight up.
// Sources: d = 0.3105, 0, 0.4, 0, 0.39, 0, 0.078 m and alpha = +-pi/2 (Gaz, Flacco, De Luca,
// "Identifying the dynamic model used by the KUKA LWR", ICRA 2014); ranges +-170 deg (A1, A3, A5,
// A7) and +-120 deg (A2, A4, A6), axis speeds 110, 110, 128, 128, 204, 184, 184 deg/s (KUKA
// LWR 4+ specification sheet).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace seek::kinematics {

inline constexpr int kJoints = 7;
using Joints = Eigen::Matrix<double, kJoints, 1>;
using Jacobian = Eigen::Matrix<double, 6, kJoints>;  // rows: linear (m/rad), angular (rad/rad)

struct Lwr4 {
  static constexpr std::array<double, kJoints> d = {0.3105, 0, 0.4, 0, 0.39, 0, 0.078};  // m
  static constexpr double kHalfPi = 1.5707963267948966;
  static constexpr std::array<double, kJoints> alpha = {kHalfPi, -kHalfPi, -kHalfPi, kHalfPi,
                                                        kHalfPi, -kHalfPi, 0};
  static constexpr std::array<double, kJoints> range_deg = {170, 120, 170, 120, 170, 120, 170};
  static constexpr std::array<double, kJoints> speed_deg = {110, 110, 128, 128, 204, 184, 184};
  // The forearm, the length that puts the Jacobian's rotation rows in metres (singular_margin).
  static constexpr double kCharacteristicLength = 0.39;
};

// The flange's pose in the base frame.
Eigen::Isometry3d flange_pose(const Joints& q);
// The geometric Jacobian of the flange origin, in base axes.
Jacobian jacobian(const Joints& q);
// How far the arm is from a singularity: the smallest singular value of the Jacobian with its
// rotation rows scaled by the forearm's length (m/rad). The stretched elbow (A4 = 0) and the
// aligned wrist (A6 = 0) take it to 0; the tool's slowest direction moves this far per radian.
double singular_margin(const Jacobian& j);

// The flange's error from `target`: translation (m) and rotation (rad, axis-angle) in base axes.
Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& target,
                                       const Eigen::Isometry3d& at);

struct Reach {
  double position_error = 0;  // m
  double rotation_error = 0;  // rad
  int iterations = 0;
  bool converged = false;
};

// Damped least-squares steps from `q` towards `target` (q changes in place): the minimum-norm
// joint motion, as a redundant arm's Cartesian controller without a null-space task makes it.
// Stops below 1e-6 m and 1e-5 rad, or after `max_iterations`.
Reach solve(const Eigen::Isometry3d& target, Joints& q, int max_iterations);

// Joint limits in radians.
double range(int joint);
double speed(int joint);

}  // namespace seek::kinematics
