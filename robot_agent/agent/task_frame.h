#pragma once
// A cell's fixture frame from three points taught on it (configuration task_frame): its axes
// become the plans' search frame, so a skill taught on one cell runs on a fixture turned on
// another. The tool stays upright, so a tilted fixture is searched in the base's horizontal
// plane turned by the frame's yaw: at 5 degrees of tilt, distances shrink by 0.4 % and the
// surface rises 1.7 mm over 20 mm, which the compliant z of the press follows.

#include <Eigen/Core>
#include <optional>

#include "seek/v1/agent.pb.h"

namespace seek::agent {

struct TaskFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // base frame, m
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d y_axis = Eigen::Vector3d::UnitY();
  Eigen::Vector3d z_axis = Eigen::Vector3d::UnitZ();  // the fixture's normal, upwards
  double yaw() const;   // rad: the x axis's direction in the base's horizontal plane
  double tilt() const;  // rad: the plane's from the horizontal
};

inline constexpr double kFrameMinSpacing = 0.020;  // m between taught points, and off the x axis
inline constexpr double kFrameMaxTilt = 5 * 3.14159265358979323846 / 180;  // rad

// The frame of origin, a point on +x and a point in the plane on the +y side. Throws
// InputError("task_frame.<point>", ...) naming the points: two closer than 20 mm, the plane
// point within 20 mm of the x axis (the three in a line), or a tilt above 5 degrees.
TaskFrame task_frame_of(const Eigen::Vector3d& origin, const Eigen::Vector3d& on_x,
                        const Eigen::Vector3d& in_plane);
// From the configuration ("x,y,z" each): nullopt when none is set; InputError naming the key
// for a point that is not three numbers, or for only some of the three.
std::optional<TaskFrame> task_frame_of(const v1::TaskFrameConfig& config);

}  // namespace seek::agent
