#pragma once
// The wrist force/torque sensor between the arm and the tool, as seek-sim's KRC reports it over
// FRI: the contact wrench plus what a real sensor adds. Each addition is off by default (an
// ideal sensor, as every campaign in docs/experiments ran); sources in services/sim/README.md
// "The wrist sensor".
//   - the tool's weight: the mass below the sensor, read as -m g along the base's z (the tool
//     stays vertical: plans turn it about z only, which leaves its weight's reading unchanged);
//   - an offset of the zero, in the sensor's frame;
//   - a drift of that zero, linear in the time since the sensor was powered (the campaign's
//     start);
//   - white noise on each force component, seeded afresh at each command mode: a lockstep
//     campaign stays reproducible (the drift does not: it counts the time since power-on,
//     which in lockstep includes the waits for plans, as long as the planner's wall time).
// What a tare in free space removes: the weight, the offset and the drift so far. What it cannot:
// the noise, and the drift after it.

#include <Eigen/Core>
#include <cstdint>

#include "services/base/random.h"

namespace seek::sim {

struct WristSensorModel {
  double tool_mass = 0;                             // kg below the sensor
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();   // N, sensor frame
  Eigen::Vector3d drift = Eigen::Vector3d::Zero();  // N/s, sensor frame
  double noise = 0;                                 // N, std of each force component per sample
  bool ideal() const { return tool_mass == 0 && bias.isZero() && drift.isZero() && noise == 0; }
};

class WristSensor {
 public:
  using Wrench = Eigen::Matrix<double, 6, 1>;  // fx fy fz tx ty tz, sensor frame

  explicit WristSensor(WristSensorModel model = {}, std::uint64_t seed = 0)
      : model_(model), seed_(seed), random_(seed) {}
  // The reading of the contact wrench `contact` (sensor frame), `dt` s after the last one.
  // Real-time safe: fixed-size maths.
  Wrench read(const Wrench& contact, double dt);
  // Command mode begins (friStart): the noise restarts from its own seed and the count of
  // command-mode entries, so each trial reads the same noise however long the monitor-mode
  // wait before it (a planner's wall time) lasted.
  void begin_command_mode() { random_ = Random(seed_ + ++command_modes_); }
  const WristSensorModel& model() const { return model_; }

 private:
  WristSensorModel model_;
  std::uint64_t seed_;
  std::uint64_t command_modes_ = 0;
  Random random_;
  double powered_for_ = 0;  // s
};

}  // namespace seek::sim
