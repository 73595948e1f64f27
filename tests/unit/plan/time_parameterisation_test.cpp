#include "services/planner/plan/time_parameterisation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "services/base/error.h"

namespace seek::plan {
namespace {

Eigen::MatrixXd square_path() {
  Eigen::MatrixXd p(5, 2);
  p << 0, 0, 0.01, 0, 0.01, 0.01, 0, 0.01, 0, 0.02;
  return p;
}

TEST(TimeParameterisation, ConstantSpeedWithBoundedRamps) {
  const double speed = 0.01, acceleration = 0.05, period = 0.01;
  const TimedPath timed =
      time_parameterise(square_path(), Eigen::Vector2d::Ones(), speed, acceleration, period);
  EXPECT_NEAR(timed.path_length, 0.04, 1e-15);
  // T = L / v + v / a
  EXPECT_NEAR(timed.duration, 0.04 / speed + speed / acceleration, 1e-12);
  EXPECT_EQ(timed.t[0], 0.0);
  EXPECT_EQ(timed.t[timed.t.size() - 1], timed.duration);
  EXPECT_EQ(timed.pose.row(0), square_path().row(0));
  EXPECT_EQ(timed.pose.row(timed.pose.rows() - 1), square_path().row(4));
  for (Eigen::Index i = 1; i < timed.t.size(); ++i) {
    const double dt = timed.t[i] - timed.t[i - 1];
    ASSERT_GT(dt, 0);
    EXPECT_LE(dt, period + 1e-12);
    // Chords cut corners, so the chord speed never exceeds the path speed.
    EXPECT_LE((timed.pose.row(i) - timed.pose.row(i - 1)).norm() / dt, speed * (1 + 1e-9));
  }
  // Speed ramps: after 0.1 s at 0.05 m/s^2 the speed is 0.005 m/s, half the cruise speed.
  const double early = (timed.pose.row(11) - timed.pose.row(10)).norm() / period;
  EXPECT_NEAR(early, 0.05 * 0.105, 2e-4);
}

TEST(TimeParameterisation, ShortPathsRampUpAndDownWithoutCruising) {
  Eigen::MatrixXd p(2, 1);
  p << 0, 0.001;
  const TimedPath timed = time_parameterise(p, Eigen::VectorXd::Ones(1), 1.0, 0.1, 0.01);
  // Triangle profile: T = 2 sqrt(L / a).
  EXPECT_NEAR(timed.duration, 2 * std::sqrt(0.001 / 0.1), 1e-12);
}

TEST(TimeParameterisation, RotationsAreMeasuredWithTheirLengthScale) {
  Eigen::MatrixXd p(2, 2);
  p << 0, 0, 0, 1.0;  // 1 rad about z
  const TimedPath timed = time_parameterise(p, Eigen::Vector2d(1, 0.01), 0.01, 1.0, 0.01);
  EXPECT_NEAR(timed.path_length, 0.01, 1e-15);
}

TEST(TimeParameterisation, ResampleByArcLengthSpacesPointsEvenly) {
  Eigen::MatrixXd uneven(4, 2);
  uneven << 0, 0, 0.001, 0, 0.009, 0, 0.01, 0;
  const Eigen::MatrixXd r = resample_by_arc_length(uneven, Eigen::Vector2d::Ones(), 11);
  for (Eigen::Index i = 1; i < r.rows(); ++i)
    EXPECT_NEAR((r.row(i) - r.row(i - 1)).norm(), 0.001, 1e-15);
  // Corners are cut by chords but every point lies on the path at its arc length.
  const Eigen::MatrixXd square = resample_by_arc_length(square_path(), Eigen::Vector2d::Ones(), 5);
  EXPECT_LT((square - square_path()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(TimeParameterisation, SpeedForDuration) {
  const double v = speed_for_duration(0.05, 10.0, 0.05);
  EXPECT_NEAR(0.05 / v + v / 0.05, 10.0, 1e-12);
  try {
    speed_for_duration(1.0, 1.0, 0.1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "timing.duration");
    EXPECT_THAT(e.detail(), ::testing::HasSubstr("is too short"));
  }
}

}  // namespace
}  // namespace seek::plan
