#include "robot_agent/control/trajectory.h"

#include <algorithm>

#include "services/base/error.h"

namespace seek::control {
namespace {

// Andrew's monotone chain over the waypoints' (x, y): the hull's vertices by waypoint index,
// sorted by index (collinear points left out).
std::vector<Eigen::Index> planar_hull(const ExecutablePlan::Matrix& pose) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(pose.rows()));
  for (Eigen::Index i = 0; i < pose.rows(); ++i) order[static_cast<std::size_t>(i)] = i;
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return pose(a, 0) < pose(b, 0) || (pose(a, 0) == pose(b, 0) && pose(a, 1) < pose(b, 1));
  });
  const auto turn = [&](Eigen::Index o, Eigen::Index a, Eigen::Index b) {
    return (pose(a, 0) - pose(o, 0)) * (pose(b, 1) - pose(o, 1)) -
           (pose(a, 1) - pose(o, 1)) * (pose(b, 0) - pose(o, 0));
  };
  std::vector<Eigen::Index> hull;
  for (int pass = 0; pass < 2; ++pass) {  // the lower chain, then the upper
    const std::size_t base = hull.size();
    for (Eigen::Index p : order) {
      while (hull.size() >= base + 2 && turn(hull[hull.size() - 2], hull.back(), p) <= 0)
        hull.pop_back();
      hull.push_back(p);
    }
    hull.pop_back();  // the chain's last point starts the other one
    std::reverse(order.begin(), order.end());
  }
  if (hull.empty()) hull.push_back(0);  // one waypoint, or all in one place
  std::sort(hull.begin(), hull.end());
  hull.erase(std::unique(hull.begin(), hull.end()), hull.end());
  return hull;
}

}  // namespace

ExecutablePlan::ExecutablePlan(Eigen::VectorXd t, Matrix pose, Matrix wrench, bool pressing)
    : t_(std::move(t)), pose_(std::move(pose)), wrench_(std::move(wrench)), pressing_(pressing) {
  SEEK_CHECK(t_.size() >= 1 && pose_.rows() == t_.size() && wrench_.rows() == t_.size());
  tangent_ = Matrix::Zero(pose_.rows(), 4);
  for (Eigen::Index i = 1; i + 1 < pose_.rows(); ++i) {
    tangent_.row(i) = (pose_.row(i + 1) - pose_.row(i - 1)) / (t_[i + 1] - t_[i - 1]);
  }
  for (Eigen::Index i = 1; i < pose_.rows(); ++i) {
    const double speed =
        (pose_.row(i).head<2>() - pose_.row(i - 1).head<2>()).norm() / (t_[i] - t_[i - 1]);
    if (speed > max_speed_) {
      max_speed_ = speed;
      fastest_waypoint_ = i;
    }
  }
  hull_ = planar_hull(pose_);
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
