// seek-sim's wrist sensor model: each addition to the contact wrench as specified, and the same
// seed reading the same.

#include "services/sim/wrist_sensor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace seek::sim {
namespace {

using Wrench = WristSensor::Wrench;

Wrench contact() {
  Wrench w;
  w << 1, 2, 10, 0.1, 0.2, 0.3;
  return w;
}

TEST(WristSensorModel, AnIdealSensorReadsTheContactExactly) {
  WristSensor sensor;
  EXPECT_TRUE(sensor.model().ideal());
  EXPECT_EQ(sensor.read(contact(), 0.001), contact());
}

TEST(WristSensorModel, TheToolsWeightOffsetAndDriftAddUp) {
  WristSensorModel model;
  model.tool_mass = 0.5;
  model.bias = Eigen::Vector3d(1, -1, 2);
  model.drift = Eigen::Vector3d(0, 0.1, 0);  // N/s
  WristSensor sensor(model);
  Wrench reading;
  for (int i = 0; i < 1000; ++i) reading = sensor.read(contact(), 0.001);  // 1 s
  EXPECT_NEAR(reading[0], 1 + 1, 1e-9);
  EXPECT_NEAR(reading[1], 2 - 1 + 0.1, 1e-9);
  EXPECT_NEAR(reading[2], 10 + 2 - 0.5 * 9.80665, 1e-9);
  EXPECT_EQ(reading.tail<3>(), contact().tail<3>());  // torques untouched
}

TEST(WristSensorModel, NoiseHasTheStatedSpreadAndTheSameSeedReadsTheSame) {
  WristSensorModel model;
  model.noise = 0.07;
  WristSensor a(model, 5), b(model, 5), c(model, 6);
  double sum = 0, squares = 0;
  constexpr int kSamples = 20000;
  bool differs = false;
  for (int i = 0; i < kSamples; ++i) {
    const Wrench r = a.read(Wrench::Zero(), 0.001);
    EXPECT_EQ(r, b.read(Wrench::Zero(), 0.001));
    differs = differs || r != c.read(Wrench::Zero(), 0.001);
    sum += r[0];
    squares += r[0] * r[0];
  }
  const double mean = sum / kSamples;
  EXPECT_NEAR(mean, 0, 0.003);
  EXPECT_NEAR(std::sqrt(squares / kSamples - mean * mean), 0.07, 0.003);
  EXPECT_TRUE(differs);
}

// However many readings the monitor-mode wait before a trial took, the trial reads the same
// noise: it restarts at each command mode.
TEST(WristSensorModel, EachCommandModeReadsTheSameNoiseHoweverLongTheWaitBeforeIt) {
  WristSensorModel model;
  model.noise = 0.07;
  WristSensor short_wait(model, 5), long_wait(model, 5);
  for (int i = 0; i < 10; ++i) short_wait.read(Wrench::Zero(), 0.001);
  for (int i = 0; i < 5000; ++i) long_wait.read(Wrench::Zero(), 0.001);
  short_wait.begin_command_mode();
  long_wait.begin_command_mode();
  for (int i = 0; i < 100; ++i)
    EXPECT_EQ(short_wait.read(Wrench::Zero(), 0.001), long_wait.read(Wrench::Zero(), 0.001));
}

}  // namespace
}  // namespace seek::sim
