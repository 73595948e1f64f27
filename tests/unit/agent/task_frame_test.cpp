// A cell's fixture frame from three taught points: its axes from points on a turned and tilted
// fixture, and each bad teach refused naming the points.

#include "robot_agent/agent/task_frame.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>

#include "services/base/error.h"

namespace seek::agent {
namespace {

using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180;

// The three points of a fixture at `origin`, turned `yaw` and tilted `tilt` about its own x
// axis, 50 mm along +x and 40 mm along +y.
struct Points {
  Eigen::Vector3d origin, on_x, in_plane;
};
Points fixture(double yaw, double tilt, Eigen::Vector3d origin = {0.54, 0.02, 0.26}) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()))
                                .matrix();
  return {origin, origin + r * Eigen::Vector3d(0.05, 0, 0),
          origin + r * Eigen::Vector3d(0.01, 0.04, 0)};
}

std::string refusal(const Points& p) {
  try {
    task_frame_of(p.origin, p.on_x, p.in_plane);
  } catch (const InputError& e) {
    return std::string(e.where()) + ": " + e.detail();
  }
  return "";
}

TEST(TaskFrame, AFixtureTurned30DegreesAndTilted2HasThoseAxes) {
  const Points p = fixture(30 * kDeg, 2 * kDeg);
  const TaskFrame f = task_frame_of(p.origin, p.on_x, p.in_plane);
  EXPECT_NEAR(f.yaw(), 30 * kDeg, 1e-12);
  EXPECT_NEAR(f.tilt(), 2 * kDeg, 1e-12);
  EXPECT_TRUE(f.origin.isApprox(p.origin));
  EXPECT_NEAR(f.x_axis.dot(f.y_axis), 0, 1e-12);  // a point off square still makes square axes
}

TEST(TaskFrame, PointsCloserThan20MillimetresAreRefusedNamingThem) {
  Points p = fixture(0, 0);
  p.on_x = p.origin + Eigen::Vector3d(0.012, 0, 0);
  EXPECT_THAT(refusal(p),
              HasSubstr("task_frame.on_x: the points origin and on_x are 12.0 mm apart"));
}

TEST(TaskFrame, ThreePointsInALineAreRefused) {
  Points p = fixture(0, 0);
  p.in_plane = p.origin + Eigen::Vector3d(0.08, 0.005, 0);
  EXPECT_THAT(refusal(p), HasSubstr("task_frame.in_plane: the three points are in a line (in_plane "
                                    "is 5.0 mm off the line"));
}

TEST(TaskFrame, APlanePointOnTheMinusYSideIsRefused) {
  Points p = fixture(0, 0);
  p.in_plane = p.origin + Eigen::Vector3d(0.01, -0.04, 0);
  EXPECT_THAT(refusal(p), HasSubstr("z axis points down"));
}

TEST(TaskFrame, AFixtureTiltedMoreThan5DegreesIsRefused) {
  EXPECT_THAT(refusal(fixture(0, 7 * kDeg)), HasSubstr("tilted 7.0 degrees"));
  EXPECT_EQ(refusal(fixture(0, 4.9 * kDeg)), "");
}

TEST(TaskFrame, TheConfigurationsPointsAreThreeNumbersAndAllThree) {
  v1::TaskFrameConfig c;
  EXPECT_FALSE(task_frame_of(c).has_value());
  c.set_origin("0.54,0,0.26");
  c.set_on_x("0.59, 0, 0.26");
  try {
    task_frame_of(c);
    ADD_FAILURE() << "two points of three were accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "task_frame.in_plane");
  }
  c.set_in_plane("0.55,0.04");
  try {
    task_frame_of(c);
    ADD_FAILURE() << "a point of two numbers was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "task_frame.in_plane");
    EXPECT_THAT(e.detail(), HasSubstr("got '0.55,0.04'"));
  }
  c.set_in_plane("0.55,0.04,0.26");
  const std::optional<TaskFrame> f = task_frame_of(c);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(f->yaw(), 0, 1e-12);
}

}  // namespace
}  // namespace seek::agent
