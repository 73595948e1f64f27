#include "robot_agent/control/search_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace seek::control {
namespace {

TEST(SearchController, MapsTheSearchFrameToTheRobotAndAddsTheWrenches) {
  ControllerSettings settings;
  settings.motion_aligned_stiffness = false;
  settings.pressing_force = 12;
  SearchController controller(settings);
  const double quarter = std::numbers::pi / 2;
  controller.set_origin(ToolVector(0.1, 0.2, 0.05, quarter));
  controller.set_contact_height(0.049);  // touched 1 mm below the start
  ExecutablePlan::Sample sample{ToolVector(0.01, 0.002, 0, 0.1), ToolVector::Zero(),
                                ToolVector(2, 0, 0, 0.05)};
  const ImpedanceCommand c = controller.command(sample, false);
  // Search x is base y when the tool started turned a quarter: (0.1 - 0.002, 0.2 + 0.01).
  EXPECT_NEAR(c.setpoint[0], 0.098, 1e-15);
  EXPECT_NEAR(c.setpoint[1], 0.21, 1e-15);
  // The press: a setpoint the pressing force over the z stiffness below the surface.
  EXPECT_NEAR(c.setpoint[2], 0.049 - 12.0 / 100, 1e-15);
  EXPECT_NEAR(c.setpoint[3], quarter + 0.1, 1e-15);
  EXPECT_NEAR(c.wrench[0], 0.0, 1e-15);
  EXPECT_NEAR(c.wrench[1], 2.0, 1e-15);
  EXPECT_EQ(c.wrench[2], 0.0);  // no ideal force along z
  EXPECT_EQ(c.wrench[3], 0.05);
  EXPECT_EQ(c.stiffness, ToolVector(1500, 1500, 100, 20));
  EXPECT_EQ(c.stiffness_tilt, settings.stiffness_tilt);
  EXPECT_TRUE(controller.to_search(controller.to_base(sample.pose)).isApprox(sample.pose, 1e-12));

  // A plan that carries Fz presses with its magnitude instead.
  sample.wrench[2] = -7;
  EXPECT_NEAR(controller.command(sample, true).setpoint[2], 0.049 - 7.0 / 100, 1e-15);
  // Without feed-forward: no superposed wrench at all.
  settings.feed_forward = false;
  SearchController bare(settings);
  bare.set_origin(ToolVector(0.1, 0.2, 0.05, quarter));
  const ImpedanceCommand plain = bare.command(sample, true);
  EXPECT_EQ(plain.wrench, ToolVector::Zero());
}

TEST(SearchController, StiffAlongTheMotionCompliantAcrossIt) {
  ControllerSettings settings;
  settings.stiffness_along = 2000;
  settings.stiffness_perpendicular = 200;
  SearchController controller(settings);
  controller.set_origin(ToolVector::Zero());
  ExecutablePlan::Sample along_x{ToolVector::Zero(), ToolVector(0.01, 0, 0, 0), ToolVector::Zero()};
  ImpedanceCommand c = controller.command(along_x, false);
  EXPECT_NEAR(c.stiffness[0], 2000, 1e-9);
  EXPECT_NEAR(c.stiffness[1], 200, 1e-9);
  ExecutablePlan::Sample diagonal{ToolVector::Zero(), ToolVector(0.01, 0.01, 0, 0),
                                  ToolVector::Zero()};
  c = controller.command(diagonal, false);
  EXPECT_NEAR(c.stiffness[0], 1100, 1e-9);  // 200 + 1800 / 2
  EXPECT_NEAR(c.stiffness[1], 1100, 1e-9);
  // Standing still keeps the last direction.
  c = controller.command({ToolVector::Zero(), ToolVector::Zero(), ToolVector::Zero()}, false);
  EXPECT_NEAR(c.stiffness[0], 1100, 1e-9);
}

TEST(CommandFilter, RateLimitsClampsAndNeverPassesNonFiniteValues) {
  CommandFilter filter({});
  filter.reset(ToolVector(0.1, 0, 0, 0));
  ImpedanceCommand c;
  c.setpoint = ToolVector(0.2, 0, 0, 1.0);  // 10 cm and 1 rad away
  c.stiffness = ToolVector(9000, -5, 100, 1000);
  c.damping = ToolVector(2, 0, 0.7, 0.7);
  c.wrench = ToolVector(0, 0, -500, 50);
  EXPECT_TRUE(filter.apply(c));
  EXPECT_NEAR(c.setpoint[0], 0.1015, 1e-15);  // one step of 1.5 mm
  EXPECT_NEAR(c.setpoint[3], 0.015, 1e-15);
  EXPECT_EQ(c.stiffness, ToolVector(5000, 0.01, 100, 300));
  EXPECT_EQ(c.damping, ToolVector(1.0, 0.1, 0.7, 0.7));
  EXPECT_NEAR(c.wrench.head<3>().norm(), 100, 1e-9);
  EXPECT_EQ(c.wrench[3], 10.0);

  ImpedanceCommand bad;
  bad.setpoint[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(filter.apply(bad));
  EXPECT_TRUE(bad.setpoint.allFinite());
  EXPECT_EQ(bad.setpoint, filter.last_setpoint());
  EXPECT_TRUE(bad.wrench.isZero());
}

}  // namespace
}  // namespace seek::control
