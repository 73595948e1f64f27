#include "services/sim/wrist_sensor.h"

namespace seek::sim {
namespace {

constexpr double kGravity = 9.80665;  // m/s², standard gravity

}  // namespace

WristSensor::Wrench WristSensor::read(const Wrench& contact, double dt) {
  powered_for_ += dt;
  if (model_.ideal()) return contact;
  Wrench reading = contact;
  reading.head<3>() += model_.bias + model_.drift * powered_for_;
  reading[2] -= model_.tool_mass * kGravity;
  if (model_.noise > 0) {
    for (int i = 0; i < 3; ++i) reading[i] += model_.noise * random_.normal();
  }
  return reading;
}

}  // namespace seek::sim
