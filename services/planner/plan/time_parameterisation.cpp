#include "services/planner/plan/time_parameterisation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "services/base/error.h"
#include "services/base/number_format.h"

namespace seek::plan {
namespace {

// Cumulative scaled arc length at every vertex.
Eigen::VectorXd cumulative_length(const Eigen::MatrixXd& path, const Eigen::VectorXd& scales) {
  Eigen::VectorXd s(path.rows());
  s[0] = 0;
  for (Eigen::Index i = 1; i < path.rows(); ++i) {
    s[i] = s[i - 1] + (path.row(i) - path.row(i - 1)).transpose().cwiseProduct(scales).norm();
  }
  return s;
}

// The point at arc length `target`, walking the vertex index forward (targets are monotone).
Eigen::RowVectorXd point_at(const Eigen::MatrixXd& path, const Eigen::VectorXd& s, double target,
                            Eigen::Index& segment) {
  const Eigen::Index last = path.rows() - 1;
  while (segment < last - 1 && s[segment + 1] < target) ++segment;
  if (last == 0) return path.row(0);
  const double span = s[segment + 1] - s[segment];
  const double alpha = span > 0 ? std::clamp((target - s[segment]) / span, 0.0, 1.0) : 0.0;
  return (1 - alpha) * path.row(segment) + alpha * path.row(segment + 1);
}

}  // namespace

double polyline_length(const Eigen::MatrixXd& path, const Eigen::VectorXd& scales) {
  return path.rows() < 2 ? 0.0 : cumulative_length(path, scales)[path.rows() - 1];
}

Eigen::MatrixXd resample_by_arc_length(const Eigen::MatrixXd& path, const Eigen::VectorXd& scales,
                                       Eigen::Index count) {
  SEEK_CHECK(count >= 2 && path.rows() >= 1);
  const Eigen::VectorXd s = cumulative_length(path, scales);
  const double total = s[s.size() - 1];
  Eigen::MatrixXd out(count, path.cols());
  Eigen::Index segment = 0;
  for (Eigen::Index i = 0; i < count; ++i) {
    const double target = total * static_cast<double>(i) / static_cast<double>(count - 1);
    out.row(i) = point_at(path, s, target, segment);
  }
  out.row(0) = path.row(0);
  out.row(count - 1) = path.row(path.rows() - 1);
  return out;
}

double speed_for_duration(double length, double duration, double max_acceleration) {
  // T = L / v + v / a  =>  v^2 - a T v + a L = 0; the smaller root cruises longest.
  const double discriminant = duration * duration - 4 * length / max_acceleration;
  if (!(duration > 0) || discriminant < 0) {
    const double shortest = 2 * std::sqrt(length / max_acceleration);
    throw InputError("timing.duration", format_double(duration) + " s is too short for a path of " +
                                            format_double(length) + " m at an acceleration of " +
                                            format_double(max_acceleration) +
                                            " m/s^2; it needs at least " + format_double(shortest) +
                                            " s");
  }
  return 0.5 * max_acceleration * (duration - std::sqrt(discriminant));
}

TimedPath time_parameterise(const Eigen::MatrixXd& path, const Eigen::VectorXd& scales,
                            double speed, double max_acceleration, double period) {
  SEEK_CHECK(path.rows() >= 1 && speed > 0 && max_acceleration > 0 && period > 0);
  TimedPath out;
  const Eigen::VectorXd s = cumulative_length(path, scales);
  const double length = s[s.size() - 1];
  out.path_length = length;
  if (!(length > 0)) {
    out.t = Eigen::VectorXd::Zero(1);
    out.pose = path.topRows(1);
    return out;
  }

  // Trapezoid: ramp up for v/a, cruise, ramp down; a triangle when the path is too short.
  const double peak = std::min(speed, std::sqrt(length * max_acceleration));
  const double ramp_time = peak / max_acceleration;
  const double ramp_length = 0.5 * peak * ramp_time;
  const double cruise_time = (length - 2 * ramp_length) / peak;
  const double duration = 2 * ramp_time + cruise_time;
  out.duration = duration;
  auto distance_at = [&](double t) {
    if (t <= ramp_time) return 0.5 * max_acceleration * t * t;
    if (t <= ramp_time + cruise_time) return ramp_length + peak * (t - ramp_time);
    const double left = duration - t;
    return length - 0.5 * max_acceleration * left * left;
  };

  // Every period, and the end exactly (merged with the last tick when closer than 1 % of it).
  auto ticks = static_cast<Eigen::Index>(std::floor(duration / period));
  if (duration - static_cast<double>(ticks) * period < 0.01 * period) --ticks;
  const Eigen::Index count = std::max<Eigen::Index>(2, ticks + 2);
  out.t.resize(count);
  out.pose.resize(count, path.cols());
  Eigen::Index segment = 0;
  for (Eigen::Index i = 0; i < count; ++i) {
    const double t = i + 1 < count ? static_cast<double>(i) * period : duration;
    out.t[i] = t;
    out.pose.row(i) = point_at(path, s, std::clamp(distance_at(t), 0.0, length), segment);
  }
  out.pose.row(0) = path.row(0);
  out.pose.row(count - 1) = path.row(path.rows() - 1);
  return out;
}

}  // namespace seek::plan
