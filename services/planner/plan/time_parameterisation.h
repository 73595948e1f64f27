#pragma once
// A geometric path becomes waypoints in time: constant speed along the path with the
// acceleration bounded at the start and the end (a trapezoidal speed profile), sampled every
// period. Speeds and lengths are measured in the scaled motion space (rotations times the
// rotation length scale).

#include <Eigen/Core>

namespace seek::plan {

struct TimedPath {
  Eigen::VectorXd t;       // s, 0 first, strictly increasing, the last exactly the duration
  Eigen::MatrixXd pose;    // one row per waypoint, natural units
  double path_length = 0;  // m (scaled)
  double duration = 0;     // s
};

// Length of a polyline (one point per row) in the metric diag(scales).
double polyline_length(const Eigen::MatrixXd& path, const Eigen::VectorXd& scales);

// The polyline resampled at `count` points equally spaced in arc length (ends kept).
Eigen::MatrixXd resample_by_arc_length(const Eigen::MatrixXd& path, const Eigen::VectorXd& scales,
                                       Eigen::Index count);

// The cruise speed that covers `length` in `duration` with ramps at `max_acceleration`;
// throws InputError naming "timing.duration" when no speed can.
double speed_for_duration(double length, double duration, double max_acceleration);

// Waypoints along `path` (at least one point): v = speed, |a| <= max_acceleration, every period.
TimedPath time_parameterise(const Eigen::MatrixXd& path, const Eigen::VectorXd& scales,
                            double speed, double max_acceleration, double period);

}  // namespace seek::plan
