#pragma once
// Skills built directly from known parameters, for planner tests.

#include <Eigen/Core>

#include "services/planner/learn/skill.h"

namespace seek::testing {

// x, y search (the paper's 2-D peg-in-hole) with friction-like dynamics: a = 200 v + 0.1 N.
inline learn::Skill planar_skill() {
  learn::Skill skill;
  skill.id = "planar-test-skill";
  skill.motion = {Channel::kX, Channel::kY};
  skill.wrench = {Channel::kFx, Channel::kFy};
  Eigen::Matrix2d s;
  s << 1.0e-4, 2.0e-5, 2.0e-5, 6.0e-5;  // ~1 cm and ~0.8 cm
  skill.exploration.mixture.components.push_back({1.0, Eigen::Vector2d(0.004, -0.006), s});
  // Joint over (vx, vy, ax, ay): a = G v + b + noise.
  const Eigen::Matrix2d s_vv = Eigen::Matrix2d::Identity() * 1e-4;
  const Eigen::Matrix2d gain = Eigen::Matrix2d::Identity() * 200.0;
  Eigen::MatrixXd joint(4, 4);
  joint << s_vv, s_vv * gain.transpose(), gain * s_vv,
      gain * s_vv * gain.transpose() + Eigen::Matrix2d::Identity() * 0.25;
  Eigen::VectorXd mean(4);
  mean << 0, 0, 0.1, 0.1;
  skill.dynamics.joint.components.push_back({1.0, mean, joint});
  skill.timing.sample_period = 0.01;
  skill.timing.moving_speed_median = 0.012;
  skill.timing.speed_median = 0.012;
  return skill;
}

// x, y, rz search (the paper's 3-D plug in socket) without dynamics.
inline learn::Skill socket_skill() {
  learn::Skill skill;
  skill.id = "socket-test-skill";
  skill.motion = {Channel::kX, Channel::kY, Channel::kRz};
  skill.rotation_length_scale = 0.01;
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  s(0, 0) = 4e-5;
  s(1, 1) = 2.5e-5;
  s(2, 2) = 0.04;  // ~11 degrees
  s(0, 2) = s(2, 0) = 2e-4;
  skill.exploration.mixture.components.push_back({1.0, Eigen::Vector3d(0.002, 0.003, 0.05), s});
  skill.timing.sample_period = 0.01;
  skill.timing.moving_speed_median = 0.01;
  return skill;
}

}  // namespace seek::testing
