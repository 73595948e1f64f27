#include "services/planner/learn/search_frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace seek::learn {
namespace {

Demonstration make_demo(std::vector<Channel> channels, int samples) {
  Demonstration demo;
  demo.name = "test";
  demo.channels = std::move(channels);
  demo.t = Eigen::VectorXd::LinSpaced(samples, 0.0, 0.01 * (samples - 1));
  demo.values = Eigen::MatrixXd::Zero(samples, static_cast<Eigen::Index>(demo.channels.size()));
  return demo;
}

TEST(SearchFrame, TranslatesToTheFirstPose) {
  Demonstration demo = make_demo({Channel::kX, Channel::kY, Channel::kFx}, 10);
  for (int i = 0; i < 10; ++i) demo.values.row(i) << 0.4 + 0.001 * i, 0.05, 3.0;
  const Demonstration frame = to_search_frame(demo);
  EXPECT_DOUBLE_EQ(frame.values(0, 0), 0.0);
  EXPECT_NEAR(frame.values(9, 0), 0.009, 1e-15);
  EXPECT_DOUBLE_EQ(frame.values(5, 1), 0.0);
  EXPECT_DOUBLE_EQ(frame.values(5, 2), 3.0);  // wrench is not translated
}

TEST(SearchFrame, RotatesIntoTheStartOrientationAboutZ) {
  Demonstration demo =
      make_demo({Channel::kX, Channel::kY, Channel::kRz, Channel::kFx, Channel::kFy}, 10);
  const double rz0 = std::numbers::pi / 2;  // tool x axis along world y
  for (int i = 0; i < 10; ++i) demo.values.row(i) << 1.0, 2.0 + 0.01 * i, rz0 + 0.1, 0.0, 5.0;
  demo.values(0, 2) = rz0;
  const Demonstration frame = to_search_frame(demo);
  // Moving along world +y is moving along the start's +x.
  EXPECT_NEAR(frame.values(9, 0), 0.09, 1e-12);
  EXPECT_NEAR(frame.values(9, 1), 0.0, 1e-12);
  EXPECT_NEAR(frame.values(9, 2), 0.1, 1e-12);
  EXPECT_NEAR(frame.values(9, 3), 5.0, 1e-12);  // world fy -> start fx
  EXPECT_NEAR(frame.values(9, 4), 0.0, 1e-12);
}

TEST(SearchFrame, UnwrapsRotations) {
  Demonstration demo = make_demo({Channel::kX, Channel::kRz}, 10);
  for (int i = 0; i < 10; ++i) {
    const double angle = 3.0 + 0.05 * i;  // crosses pi
    demo.values(i, 1) = std::remainder(angle, 2 * std::numbers::pi);
  }
  const Demonstration unwrapped = unwrap_rotations(demo);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(unwrapped.values(i, 1), 3.0 + 0.05 * i, 1e-12);
}

TEST(SearchFrame, DetectsAndResamplesIrregularPeriods) {
  Demonstration demo = make_demo({Channel::kX}, 11);
  EXPECT_FALSE(has_irregular_period(demo));
  demo.t << 0, 0.01, 0.021, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1;
  for (int i = 0; i < 11; ++i)
    demo.values(i, 0) = 2 * demo.t[i];  // linear: exact under interpolation
  EXPECT_TRUE(has_irregular_period(demo));
  EXPECT_DOUBLE_EQ(median_period(demo), 0.01 - 0.0 + (0.04 - 0.03) - 0.01);
  const Demonstration uniform = resample_uniform(demo, 0.01);
  ASSERT_EQ(uniform.samples(), 11);
  for (int i = 0; i < 11; ++i) {
    EXPECT_NEAR(uniform.t[i], 0.01 * i, 1e-15);
    EXPECT_NEAR(uniform.values(i, 0), 0.02 * i, 1e-15);
  }
  EXPECT_FALSE(has_irregular_period(uniform));
}

}  // namespace
}  // namespace seek::learn
