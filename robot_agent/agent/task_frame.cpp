#include "robot_agent/agent/task_frame.h"

#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <string>

#include "services/base/error.h"

namespace seek::agent {
namespace {

std::string mm(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", metres * 1000);
  return text;
}

Eigen::Vector3d point_of(const std::string& text, const std::string& key) {
  Eigen::Vector3d p;
  const char* at = text.data();
  const char* end = text.data() + text.size();
  for (int i = 0; i < 3; ++i) {
    while (at < end && *at == ' ') ++at;
    const auto [next, error] = std::from_chars(at, end, p[i]);
    const bool last = i == 2;
    if (error != std::errc() || !std::isfinite(p[i]) || (!last && (next == end || *next != ',')) ||
        (last && next != end)) {
      throw InputError(
          "task_frame." + key,
          "expected a point as x,y,z in metres (three numbers, commas between), got '" + text +
              "'");
    }
    at = next + 1;
  }
  return p;
}

}  // namespace

double TaskFrame::yaw() const { return std::atan2(x_axis.y(), x_axis.x()); }

double TaskFrame::tilt() const { return std::acos(std::clamp(z_axis.z(), -1.0, 1.0)); }

TaskFrame task_frame_of(const Eigen::Vector3d& origin, const Eigen::Vector3d& on_x,
                        const Eigen::Vector3d& in_plane) {
  const struct {
    const Eigen::Vector3d& a;
    const Eigen::Vector3d& b;
    const char *key, *names;
  } pairs[] = {{origin, on_x, "on_x", "origin and on_x"},
               {origin, in_plane, "in_plane", "origin and in_plane"},
               {on_x, in_plane, "in_plane", "on_x and in_plane"}};
  for (const auto& p : pairs) {
    const double apart = (p.b - p.a).norm();
    if (apart < kFrameMinSpacing) {
      throw InputError("task_frame." + std::string(p.key),
                       std::string("the points ") + p.names + " are " + mm(apart) +
                           " apart: teach them at least 20 mm apart");
    }
  }
  TaskFrame f;
  f.origin = origin;
  f.x_axis = (on_x - origin).normalized();
  const Eigen::Vector3d across = in_plane - origin;
  const Eigen::Vector3d off_axis = across - across.dot(f.x_axis) * f.x_axis;
  if (off_axis.norm() < kFrameMinSpacing) {
    throw InputError("task_frame.in_plane",
                     "the three points are in a line (in_plane is " + mm(off_axis.norm()) +
                         " off the line through origin and on_x): teach it at least 20 mm to "
                         "the side");
  }
  f.y_axis = off_axis.normalized();
  f.z_axis = f.x_axis.cross(f.y_axis);
  if (f.z_axis.z() < 0) {
    throw InputError("task_frame.in_plane",
                     "the frame's z axis points down: teach in_plane on the +y side (to the left "
                     "of +x, seen from above)");
  }
  if (f.tilt() > kFrameMaxTilt) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "the fixture is tilted %.1f degrees from the horizontal: the tool stays "
                  "upright, so seek searches fixtures tilted up to 5 degrees",
                  f.tilt() * 180 / 3.14159265358979323846);
    throw InputError("task_frame", text);
  }
  return f;
}

std::optional<TaskFrame> task_frame_of(const v1::TaskFrameConfig& c) {
  const int set = !c.origin().empty() + !c.on_x().empty() + !c.in_plane().empty();
  if (set == 0) return std::nullopt;
  if (set != 3) {
    const char* missing = c.origin().empty() ? "origin" : c.on_x().empty() ? "on_x" : "in_plane";
    throw InputError(std::string("task_frame.") + missing,
                     "is needed: a frame is taught with all three points (origin, on_x, "
                     "in_plane)");
  }
  return task_frame_of(point_of(c.origin(), "origin"), point_of(c.on_x(), "on_x"),
                       point_of(c.in_plane(), "in_plane"));
}

}  // namespace seek::agent
