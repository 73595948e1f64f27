#include "robot_agent/control/trajectory.h"

#include "services/base/error.h"

namespace seek::control {

ExecutablePlan::ExecutablePlan(Eigen::VectorXd t, Matrix pose, Matrix wrench, bool pressing)
    : t_(std::move(t)), pose_(std::move(pose)), wrench_(std::move(wrench)), pressing_(pressing) {
  SEEK_CHECK(t_.size() >= 1 && pose_.rows() == t_.size() && wrench_.rows() == t_.size());
  tangent_ = Matrix::Zero(pose_.rows(), 4);
  for (Eigen::Index i = 1; i + 1 < pose_.rows(); ++i) {
    tangent_.row(i) = (pose_.row(i + 1) - pose_.row(i - 1)) / (t_[i + 1] - t_[i - 1]);
  }
}

ExecutablePlan::Sample ExecutablePlan::sample(double time, Eigen::Index& cursor) const {
  const Eigen::Index last = t_.size() - 1;
  if (last == 0 || time <= 0) {
    cursor = 0;
    return {pose_.row(0).transpose(), ToolVector::Zero(), wrench_.row(0).transpose()};
  }
  if (time >= t_[last]) {
    cursor = last - 1;
    return {pose_.row(last).transpose(), ToolVector::Zero(), wrench_.row(last).transpose()};
  }
  cursor = std::clamp<Eigen::Index>(cursor, 0, last - 1);
  while (cursor > 0 && t_[cursor] > time) --cursor;
  while (cursor + 1 < last && t_[cursor + 1] <= time) ++cursor;
  const Eigen::Index i = cursor;
  const double h = t_[i + 1] - t_[i];
  const double s = (time - t_[i]) / h;
  // Cubic Hermite basis and its derivative.
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  const double d00 = (6 * s2 - 6 * s) / h, d10 = 3 * s2 - 4 * s + 1, d01 = (-6 * s2 + 6 * s) / h,
               d11 = 3 * s2 - 2 * s;
  const auto p0 = pose_.row(i).transpose(), p1 = pose_.row(i + 1).transpose();
  const auto m0 = tangent_.row(i).transpose(), m1 = tangent_.row(i + 1).transpose();
  Sample out;
  out.pose = h00 * p0 + h10 * h * m0 + h01 * p1 + h11 * h * m1;
  out.velocity = d00 * p0 + d10 * m0 + d01 * p1 + d11 * m1;
  out.wrench = (1 - s) * wrench_.row(i).transpose() + s * wrench_.row(i + 1).transpose();
  return out;
}

}  // namespace seek::control
