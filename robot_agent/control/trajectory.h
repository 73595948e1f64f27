#pragma once
// A search plan ready for the 1 kHz loop: waypoints in the search frame with their feed-forward
// wrenches, and interpolation between them that is continuous in position and velocity (cubic
// Hermite with central-difference tangents; at rest at both ends).
//
// Built off the real-time thread (it allocates); sampled in it (it does not).

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "robot_agent/control/types.h"
#include "services/kinematics/path_check.h"

namespace seek::control {

struct ExecutablePlan {
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

  // The waypoints: t from 0, strictly increasing; pose (x, y, z, rz) and wrench
  // (Fx, Fy, Fz, Tz) in the search frame. `pressing`: the wrench includes Fz (the skill's
  // pressing force) - if not, the controller adds its configured pressing force.
  ExecutablePlan(Eigen::VectorXd t, Matrix pose, Matrix wrench, bool pressing);

  double duration() const { return t_[t_.size() - 1]; }
  Eigen::Index size() const { return t_.size(); }
  bool pressing() const { return pressing_; }
  ToolVector end_pose() const { return pose_.row(pose_.rows() - 1).transpose(); }
  // Waypoint i: its pose (search frame) and time.
  ToolVector waypoint(Eigen::Index i) const { return pose_.row(i).transpose(); }
  double time(Eigen::Index i) const { return t_[i]; }
  // For the real-time preflight, found at construction: the waypoints on the convex hull of
  // the planar path, by waypoint index (a turned and shifted path stays inside a box if they
  // do), and the fastest planar step between waypoints (m/s) with the waypoint it ends at.
  const std::vector<Eigen::Index>& hull() const { return hull_; }
  double max_speed() const { return max_speed_; }
  Eigen::Index fastest_waypoint() const { return fastest_waypoint_; }

  // Identity of the plan, for records (fixed size: readable in the real-time thread).
  std::array<char, 40> plan_id{};
  std::array<char, 40> skill_id{};  // the skill (version) it was planned from
  std::uint64_t seed = 0;
  int trial = 0;  // the request it answers: a trial ended since drops it
  int continuation = 0;
  // The plan walked through the arm's kinematics when it was built (off the loop): the loop
  // refuses it before it moves along it if the walk found a limit.
  kinematics::PathVerdict arm;

  struct Sample {
    ToolVector pose;
    ToolVector velocity;
    ToolVector wrench;
  };
  // The plan at time `time` (clamped to [0, duration]). `cursor` caches the segment between
  // calls: pass the same variable for increasing times. Real-time safe.
  Sample sample(double time, Eigen::Index& cursor) const;

 private:
  Eigen::VectorXd t_;
  Matrix pose_;
  Matrix tangent_;
  Matrix wrench_;
  bool pressing_;
  std::vector<Eigen::Index> hull_;
  double max_speed_ = 0;
  Eigen::Index fastest_waypoint_ = 0;
};

}  // namespace seek::control
