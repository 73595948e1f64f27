#include "services/sim/demonstrator.h"

#include <cmath>
#include <numbers>
#include <vector>

namespace seek::sim {

Teacher::Teacher(const Scene& scene, const ToolVector& start, bool rotate,
                 const TeacherOptions& options, std::uint64_t seed)
    : scene_(scene),
      options_(options),
      random_(seed),
      start_(start),
      rotate_(rotate),
      mass_(scene.tool.mass) {
  // The teacher's guess of the hole: part of the way there, with an error.
  belief_ = start.head<2>() + options.belief_fraction * (scene.hole.head<2>() - start.head<2>());
  belief_ += Eigen::Vector2d(random_.normal(), random_.normal()) * options.belief_error;
  angle_ = 2 * std::numbers::pi * random_.uniform();
  approach_ = last_target_ = start.head<2>();
  // A person searches about twice as far from their guess as they started from it.
  restart_radius_ = 2 * (belief_ - start.head<2>()).norm() + 0.002;
}

ToolVector Teacher::hand_force(const ToolVector& pose, const ToolVector& velocity, double time) {
  const TeacherOptions& o = options_;
  // A dip under the hand: stop there and press; after a while, sweep on.
  if (felt_since_ < 0 && -pose[2] > o.felt_dip) {
    felt_since_ = time;
    felt_at_ = pose.head<2>();
  }
  const bool feeling = felt_since_ >= 0 && time - felt_since_ < o.felt_hold;
  if (felt_since_ >= 0 && !feeling && -pose[2] <= o.felt_dip) felt_since_ = -1;
  if (feeling) next_update_ = std::max(next_update_, time);  // the sweep waits
  // Sweep: first straight towards the guess, then the spiral around it; the guess drifts.
  while (!feeling && time >= next_update_) {
    const double step = o.speed * o.sample_period;
    const Eigen::Vector2d to_guess = belief_ - approach_;
    if (to_guess.norm() > step) {
      approach_ += to_guess.normalized() * step;
    } else {
      approach_ = belief_;
      const double turn = step / std::max(radius_, 0.002);
      angle_ += turn;
      radius_ += o.pitch * turn / (2 * std::numbers::pi);
      belief_ += Eigen::Vector2d(random_.normal(), random_.normal()) * 0.00001;
      approach_ = belief_;
      if (radius_ > restart_radius_) {
        // Back past where they started: start over from the middle, the spiral shifted by half
        // a pitch so that its loops pass where the last ones did not.
        approach_ = belief_ + radius_ * Eigen::Vector2d(std::cos(angle_), std::sin(angle_));
        const double shift = 2 * std::numbers::pi * random_.uniform();
        belief_ += 0.5 * o.pitch * Eigen::Vector2d(std::cos(shift), std::sin(shift));
        radius_ = 0.001;
      }
    }
    jitter_ = 0.8 * jitter_ + Eigen::Vector2d(random_.normal(), random_.normal()) * o.tremor * 0.6;
    next_update_ += o.sample_period;
  }
  const bool spiralling = approach_ == belief_;
  const Eigen::Vector2d target =
      feeling ? felt_at_
              : Eigen::Vector2d(approach_ +
                                (spiralling ? radius_ : 0.0) *
                                    Eigen::Vector2d(std::cos(angle_), std::sin(angle_)) +
                                jitter_);
  // The hand: a damped spring to where the teacher wants the tool, plus the push a person soon
  // learns it takes to keep the tool sliding, along the way they are going.
  const Eigen::Vector2d error = target - pose.head<2>();
  const Eigen::Vector2d heading = target - last_target_;
  if (heading.norm() > 1e-9) direction_ = heading.normalized();
  last_target_ = target;
  const double hand_damping = 2 * o.hand_damping_ratio * std::sqrt(o.hand_stiffness * mass_);
  ToolVector force;
  force.head<2>() = o.hand_stiffness * error - hand_damping * velocity.head<2>();
  if (!feeling) force.head<2>() += o.hand_effort * direction_;
  // The hand is a damped grip along z too: it presses, and it does not let the tool bounce.
  force[2] = (feeling ? -o.felt_press : -o.press_force) - hand_damping * velocity[2];
  force[3] = 0;
  if (rotate_) {
    const double rz_target =
        start_[3] + o.turn_amplitude * std::sin(2 * std::numbers::pi * time / o.turn_period);
    const double rz_error = std::remainder(rz_target - pose[3], 2 * std::numbers::pi);
    const double k = o.hand_stiffness * kTurnLever * kTurnLever;  // Nm/rad of the wrist's turn
    const double turning = std::cos(2 * std::numbers::pi * time / o.turn_period);
    force[3] = k * rz_error + std::copysign(o.hand_effort * kTurnLever, turning) -
               2 * o.hand_damping_ratio * std::sqrt(k * scene_.tool.inertia_z) * velocity[3];
  }
  return force;
}

bool Teacher::done(const ToolVector& pose, double dt) {
  deep_time_ = -pose[2] >= scene_.engagement_depth ? deep_time_ + dt : 0;
  return deep_time_ >= 0.3;
}

ToolVector teacher_start(const Scene& scene, int index, int count, bool socket, Random& random,
                         double height) {
  const double angle =
      2 * std::numbers::pi * (static_cast<double>(index) + 0.3 * random.uniform()) / count;
  const double distance =
      socket ? 0.005 + 0.002 * random.uniform() : 0.032 + 0.004 * random.uniform();
  return {scene.hole[0] + distance * std::cos(angle), scene.hole[1] + distance * std::sin(angle),
          height, scene.hole[2] + (socket ? 0.15 * (2 * random.uniform() - 1) : 0)};
}

DemonstrationResult demonstrate(SimulationCell& cell, const ToolVector& start, bool rotate,
                                const TeacherOptions& o, std::uint64_t seed) {
  cell.reset(start);
  Teacher teacher(cell.scene(), start, rotate, o, seed);
  const double dt = cell.timestep();
  std::vector<double> t;
  std::vector<Eigen::Matrix<double, 8, 1>> rows;  // x y z rz fx fy fz tz
  double next_sample = 0;
  // The wrist sensor's reading of each sample: the mean over the sample period (decimation with
  // its anti-aliasing), not one physics step's contact force.
  Eigen::Matrix<double, 6, 1> wrench_sum = Eigen::Matrix<double, 6, 1>::Zero();
  int wrench_count = 0;
  DemonstrationResult result;
  for (long step = 0;; ++step) {
    const double time = static_cast<double>(step) * dt;
    cell.step_with_force(teacher.hand_force(cell.pose(), cell.velocity(), time), dt);
    wrench_sum += cell.contact_wrench();
    ++wrench_count;
    if (time >= next_sample) {
      const Eigen::Matrix<double, 6, 1> wrench = wrench_sum / wrench_count;
      wrench_sum.setZero();
      wrench_count = 0;
      Eigen::Matrix<double, 8, 1> row;
      const ToolVector now = cell.pose();
      row << now[0], now[1], now[2], now[3], wrench[0], wrench[1], wrench[2], wrench[5];
      t.push_back(time);
      rows.push_back(row);
      next_sample += o.sample_period;
    }
    // Done: dropped into the hole and stayed there a moment; or out of time.
    if (teacher.done(cell.pose(), dt)) {
      result.inserted = true;
      result.time = time;
      break;
    }
    if (time >= o.max_time) {
      result.time = time;
      break;
    }
  }

  Demonstration& demo = result.demonstration;
  demo.channels = rotate
                      ? std::vector<Channel>{Channel::kX,  Channel::kY,  Channel::kZ,  Channel::kRz,
                                             Channel::kFx, Channel::kFy, Channel::kFz, Channel::kTz}
                      : std::vector<Channel>{Channel::kX,  Channel::kY,  Channel::kZ,
                                             Channel::kFx, Channel::kFy, Channel::kFz};
  demo.t = Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
  demo.values.resize(static_cast<Eigen::Index>(rows.size()),
                     static_cast<Eigen::Index>(demo.channels.size()));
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
