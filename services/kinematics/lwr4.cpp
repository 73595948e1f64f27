#include "services/kinematics/lwr4.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace seek::kinematics {
namespace {

// Frame i in frame i-1: Rz(q) Tz(d) Rx(alpha) (all a = 0).
Eigen::Isometry3d link(int i, double q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ()));
  t.translate(Eigen::Vector3d(0, 0, Lwr4::d[static_cast<std::size_t>(i)]));
  t.rotate(Eigen::AngleAxisd(Lwr4::alpha[static_cast<std::size_t>(i)], Eigen::Vector3d::UnitX()));
  return t;
}

// Damping of the least-squares step (m): small against the arm, large against noise near a
// singularity.
constexpr double kDamping = 1e-3;

}  // namespace

double range(int joint) {
  return Lwr4::range_deg[static_cast<std::size_t>(joint)] * std::numbers::pi / 180;
}

double speed(int joint) {
  return Lwr4::speed_deg[static_cast<std::size_t>(joint)] * std::numbers::pi / 180;
}

Eigen::Isometry3d flange_pose(const Joints& q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < kJoints; ++i) t = t * link(i, q[i]);
  return t;
}

Jacobian jacobian(const Joints& q) {
  std::array<Eigen::Isometry3d, kJoints + 1> frames;
  frames[0] = Eigen::Isometry3d::Identity();
  for (int i = 0; i < kJoints; ++i)
    frames[static_cast<std::size_t>(i + 1)] = frames[static_cast<std::size_t>(i)] * link(i, q[i]);
  const Eigen::Vector3d tip = frames[kJoints].translation();
  Jacobian j;
  for (int i = 0; i < kJoints; ++i) {
    const Eigen::Isometry3d& f = frames[static_cast<std::size_t>(i)];
    const Eigen::Vector3d axis = f.linear().col(2);
    j.block<3, 1>(0, i) = axis.cross(tip - f.translation());
    j.block<3, 1>(3, i) = axis;
  }
  return j;
}

double singular_margin(const Jacobian& j) {
  Jacobian scaled = j;
  scaled.bottomRows<3>() *= Lwr4::kCharacteristicLength;
  // The singular values of J are the square roots of the eigenvalues of J J^T (ascending).
  const Eigen::Matrix<double, 6, 6> jj = scaled * scaled.transpose();
  const double least =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(jj, Eigen::EigenvaluesOnly)
          .eigenvalues()[0];
  return std::sqrt(std::max(0.0, least));
}

Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& target,
                                       const Eigen::Isometry3d& at) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - at.translation();
  const Eigen::AngleAxisd turn(target.linear() * at.linear().transpose());
  e.tail<3>() = turn.angle() * turn.axis();
  return e;
}

Reach solve(const Eigen::Isometry3d& target, Joints& q, int max_iterations) {
  Reach r;
  for (;;) {
    const Eigen::Matrix<double, 6, 1> e = pose_error(target, flange_pose(q));
    r.position_error = e.head<3>().norm();
    r.rotation_error = e.tail<3>().norm();
    r.converged = r.position_error < 1e-6 && r.rotation_error < 1e-5;
    if (r.converged || r.iterations >= max_iterations) return r;
    const Jacobian j = jacobian(q);
    Eigen::Matrix<double, 6, 6> jj = j * j.transpose();
    jj.diagonal().array() += kDamping * kDamping;
    q += j.transpose() * jj.ldlt().solve(e);
    ++r.iterations;
  }
}

}  // namespace seek::kinematics
