#include "robot_agent/sim/demonstrator.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "services/planner/common/random.h"

namespace seek::sim {

DemonstrationResult demonstrate(SimulationCell& cell, const ToolVector& start, bool rotate,
                                const TeacherOptions& o, std::uint64_t seed) {
  Random random(seed);
  const Scene& scene = cell.scene();
  cell.reset(start);
  const double dt = cell.timestep();
  const double mass = cell.mass();
  const double hand_damping = 2 * o.hand_damping_ratio * std::sqrt(o.hand_stiffness * mass);

  // The teacher's guess of the hole: part of the way there, with an error.
  Eigen::Vector2d belief = start.head<2>() + o.belief_fraction * (scene.hole.head<2>() - start.head<2>());
  belief += Eigen::Vector2d(random.normal(), random.normal()) * o.belief_error;
  double angle = 2 * std::numbers::pi * random.uniform();
  double radius = 0.001;
  Eigen::Vector2d jitter = Eigen::Vector2d::Zero();

  std::vector<double> t;
  std::vector<Eigen::Matrix<double, 8, 1>> rows;  // x y z rz fx fy fz tz
  double next_sample = 0, deep_time = 0;
  DemonstrationResult result;
  const int steps_per_sample = std::max(1, static_cast<int>(std::lround(o.sample_period / dt)));
  for (long step = 0;; ++step) {
    const double time = static_cast<double>(step) * dt;
    const ToolVector pose = cell.pose();
    const ToolVector velocity = cell.velocity();

    // Sweep: the target runs along the spiral at the teacher's speed; the belief drifts.
    if (step % steps_per_sample == 0) {
      const double turn = o.speed * o.sample_period / std::max(radius, 0.002);
      angle += turn;
      radius += o.pitch * turn / (2 * std::numbers::pi);
      belief += Eigen::Vector2d(random.normal(), random.normal()) * 0.00003;
      jitter = 0.8 * jitter + Eigen::Vector2d(random.normal(), random.normal()) * o.tremor * 0.6;
    }
    const Eigen::Vector2d target = belief + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle)) + jitter;
    ToolVector force;
    force.head<2>() = o.hand_stiffness * (target - pose.head<2>()) - hand_damping * velocity.head<2>();
    force[2] = -o.press_force;
    force[3] = 0;
    if (rotate) {
      const double rz_target = start[3] + o.turn_amplitude * std::sin(2 * std::numbers::pi * time / o.turn_period);
      const double k = 0.05;  // Nm/rad of the wrist's turn
      force[3] = k * std::remainder(rz_target - pose[3], 2 * std::numbers::pi) - 2 * 0.9 * std::sqrt(k * 2e-4) * velocity[3];
    }
    cell.step_with_force(force, dt);

    if (time >= next_sample) {
      const Eigen::Matrix<double, 6, 1> wrench = cell.contact_wrench();
      Eigen::Matrix<double, 8, 1> row;
      const ToolVector now = cell.pose();
      row << now[0], now[1], now[2], now[3], wrench[0], wrench[1], wrench[2], wrench[5];
      t.push_back(time);
      rows.push_back(row);
      next_sample += o.sample_period;
    }
    // Done: dropped into the hole and stayed there a moment; or out of time.
    deep_time = -cell.pose()[2] >= scene.insertion_depth ? deep_time + dt : 0;
    if (deep_time >= 0.3) {
      result.inserted = true;
      result.time = time;
      break;
    }
    if (time >= o.max_time) {
      result.time = time;
      break;
    }
  }

  learn::Demonstration& demo = result.demonstration;
  demo.channels = rotate ? std::vector<Channel>{Channel::kX, Channel::kY, Channel::kZ, Channel::kRz, Channel::kFx,
                                                Channel::kFy, Channel::kFz, Channel::kTz}
                         : std::vector<Channel>{Channel::kX, Channel::kY, Channel::kZ, Channel::kFx, Channel::kFy,
                                                Channel::kFz};
  demo.t = Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
  demo.values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(demo.channels.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    if (rotate) {
      demo.values.row(static_cast<Eigen::Index>(i)) = r.transpose();
    } else {
      demo.values.row(static_cast<Eigen::Index>(i)) << r[0], r[1], r[2], r[4], r[5], r[6];
    }
  }
  return result;
}

}  // namespace seek::sim
