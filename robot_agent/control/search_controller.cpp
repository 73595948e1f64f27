#include "robot_agent/control/search_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace seek::control {

ToolVector to_base(const ToolVector& origin, double yaw, const ToolVector& search) {
  ToolVector base;
  base.head<2>() = origin.head<2>() + turned(search.head<2>(), yaw);
  base[2] = origin[2] + search[2];
  base[3] = origin[3] + search[3];
  return base;
}

ToolVector SearchController::to_base(const ToolVector& search) const {
  return control::to_base(origin_, yaw_, search);
}

ToolVector SearchController::to_search(const ToolVector& base) const {
  ToolVector search;
  search.head<2>() = turned(base.head<2>() - origin_.head<2>(), -yaw_);
  search[2] = base[2] - origin_[2];
  search[3] = std::remainder(base[3] - origin_[3], 2 * std::numbers::pi);
  return search;
}

ImpedanceCommand SearchController::command(const ExecutablePlan::Sample& sample,
                                           bool plan_presses) {
  ImpedanceCommand c;
  c.setpoint = to_base(sample.pose);
  c.damping = ToolVector::Constant(settings_.damping);

  // Stiffness: along the planar motion, or the same in every direction.
  const Eigen::Vector2d velocity = turned(sample.velocity.head<2>(), yaw_);
  if (velocity.norm() > 1e-5) last_direction_ = velocity.normalized();
  if (settings_.motion_aligned_stiffness) {
    const double extra = settings_.stiffness_along - settings_.stiffness_perpendicular;
    c.stiffness[0] =
        settings_.stiffness_perpendicular + extra * last_direction_.x() * last_direction_.x();
    c.stiffness[1] =
        settings_.stiffness_perpendicular + extra * last_direction_.y() * last_direction_.y();
  } else {
    c.stiffness[0] = c.stiffness[1] = settings_.stiffness_along;
  }
  c.stiffness[2] = settings_.stiffness_z;
  c.stiffness[3] = settings_.stiffness_rz;
  c.stiffness_tilt = settings_.stiffness_tilt;

  // The press: a setpoint below the surface.
  const double press = plan_presses ? std::abs(sample.wrench[2]) : settings_.pressing_force;
  c.setpoint[2] = contact_[2] - press / settings_.stiffness_z;
  // Superposed wrench: the plan's feed-forward in base axes.
  if (settings_.feed_forward) {
    c.wrench.head<2>() = turned(sample.wrench.head<2>(), yaw_);
    c.wrench[3] = sample.wrench[3];
  }
  return c;
}

bool CommandFilter::apply(ImpedanceCommand& c) {
  bool clean = c.setpoint.allFinite() && c.stiffness.allFinite() && c.damping.allFinite() &&
               c.wrench.allFinite() && std::isfinite(c.stiffness_tilt);
  if (!clean) {
    c.setpoint = last_setpoint_;
    c.wrench.setZero();
    c.stiffness = ToolVector(limits_.max_stiffness, limits_.max_stiffness, limits_.max_stiffness,
                             limits_.max_stiffness_rz) *
                  0.2;
    c.damping = ToolVector::Constant(0.7);
    c.stiffness_tilt = 0.2 * limits_.max_stiffness_rz;
  }
  for (int i = 0; i < 3; ++i)
    c.stiffness[i] = std::clamp(c.stiffness[i], limits_.min_stiffness, limits_.max_stiffness);
  c.stiffness[3] = std::clamp(c.stiffness[3], limits_.min_stiffness_rz, limits_.max_stiffness_rz);
  c.stiffness_tilt =
      std::clamp(c.stiffness_tilt, limits_.min_stiffness_rz, limits_.max_stiffness_rz);
  for (int i = 0; i < 4; ++i)
    c.damping[i] = std::clamp(c.damping[i], limits_.min_damping, limits_.max_damping);
  const double force = c.wrench.head<3>().norm();
  if (force > limits_.max_force) c.wrench.head<3>() *= limits_.max_force / force;
  c.wrench[3] = std::clamp(c.wrench[3], -limits_.max_torque, limits_.max_torque);

  // Rate limit: the setpoint moves towards where it should be by at most a step per cycle.
  Eigen::Vector3d step = c.setpoint.head<3>() - last_setpoint_.head<3>();
  if (step.norm() > limits_.max_step) step *= limits_.max_step / step.norm();
  double turn = std::remainder(c.setpoint[3] - last_setpoint_[3], 2 * std::numbers::pi);
  turn = std::clamp(turn, -limits_.max_step_rz, limits_.max_step_rz);
  c.setpoint.head<3>() = last_setpoint_.head<3>() + step;
  c.setpoint[3] = last_setpoint_[3] + turn;
  last_setpoint_ = c.setpoint;
  return clean;
}

ImpedanceCommand hold_command(const ToolVector& at, const ControllerSettings& settings) {
  ImpedanceCommand c;
  c.setpoint = at;
  c.stiffness = {settings.stiffness_along, settings.stiffness_along, settings.stiffness_along,
                 settings.stiffness_rz};
  c.stiffness_tilt = settings.stiffness_tilt;
  c.damping = ToolVector::Constant(settings.damping);
  return c;
}

}  // namespace seek::control
