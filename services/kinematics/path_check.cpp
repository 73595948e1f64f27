#include "services/kinematics/path_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace seek::kinematics {
namespace {

// The flange pose for the tool pose `target`, from the one measured at `start` (`at`): moved
// as the tool moved, turned about base z as it turned.
Eigen::Isometry3d flange_for(const Eigen::Isometry3d& at, const Eigen::Vector4d& start,
                             const Eigen::Vector4d& target) {
  Eigen::Isometry3d out = at;
  out.translation() += target.head<3>() - start.head<3>();
  out.linear() =
      Eigen::AngleAxisd(target[3] - start[3], Eigen::Vector3d::UnitZ()).matrix() * at.linear();
  return out;
}

}  // namespace

const char* to_string(PathLimit limit) {
  switch (limit) {
    case PathLimit::kNone:
      return "none";
    case PathLimit::kJointRange:
      return "joint range";
    case PathLimit::kJointSpeed:
      return "joint speed";
    case PathLimit::kSingularity:
      return "singularity";
    case PathLimit::kUnreachable:
      return "unreachable";
  }
  return "?";
}

std::string describe(const PathVerdict& v) {
  char text[160];
  if (v.limit == PathLimit::kNone) {
    std::snprintf(text, sizeof text,
                  "walked: %.0f deg of joint range left at least, singular margin %.2f m/rad",
                  v.least_range_left * 180 / std::numbers::pi, v.least_singular_margin);
  } else {
    const std::string joint = v.joint >= 0 ? " of A" + std::to_string(v.joint + 1) : "";
    std::snprintf(text, sizeof text, "refused at waypoint %ld: %s%s (%.4g past %.4g)",
                  static_cast<long>(v.waypoint), to_string(v.limit), joint.c_str(), v.value,
                  v.bound);
  }
  return text;
}

PathVerdict check_path(
    const Joints& joints, const Eigen::Vector4d& start, const Eigen::VectorXd& t,
    const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>>& targets,
    const PathLimits& limits, JointPath* walked) {
  if (walked) walked->resize(targets.rows(), kJoints);
  PathVerdict v;
  v.least_range_left = std::numeric_limits<double>::infinity();
  v.least_singular_margin = std::numeric_limits<double>::infinity();
  const Eigen::Isometry3d at = flange_pose(joints);
  Joints q = joints;
  const auto refuse = [&](PathLimit limit, Eigen::Index i, int joint, double value, double bound) {
    v.limit = limit;
    v.waypoint = i;
    v.joint = joint;
    v.value = value;
    v.bound = bound;
    v.end = q;
    if (walked) walked->conservativeResize(i + 1, kJoints);
    return v;
  };
  for (Eigen::Index i = 0; i < targets.rows(); ++i) {
    const Joints before = q;
    // Getting to the first waypoint may take many steps; later ones are close to the last.
    const Reach r = solve(flange_for(at, start, targets.row(i).transpose()), q, i == 0 ? 200 : 20);
    if (walked) walked->row(i) = q.transpose();
    const double miss = std::max(r.position_error, r.rotation_error);
    if (miss > limits.reach) return refuse(PathLimit::kUnreachable, i, -1, miss, limits.reach);
    for (int j = 0; j < kJoints; ++j) {
      const double left = range(j) - std::abs(q[j]);
      v.least_range_left = std::min(v.least_range_left, left);
      if (left < limits.joint_margin)
        return refuse(PathLimit::kJointRange, i, j, q[j],
                      std::copysign(range(j) - limits.joint_margin, q[j]));
    }
    if (i > 0) {
      const double dt = t[i] - t[i - 1];
      for (int j = 0; j < kJoints; ++j) {
        const double rate = dt > 0
                                ? std::abs(q[j] - before[j]) / dt
                                : (q[j] == before[j] ? 0 : std::numeric_limits<double>::infinity());
        const double allowed = limits.speed_share * speed(j);
        if (rate > allowed) return refuse(PathLimit::kJointSpeed, i, j, rate, allowed);
      }
    }
    const double margin = singular_margin(jacobian(q));
    v.least_singular_margin = std::min(v.least_singular_margin, margin);
    if (margin < limits.singular_margin)
      return refuse(PathLimit::kSingularity, i, -1, margin, limits.singular_margin);
  }
  v.end = q;
  return v;
}

}  // namespace seek::kinematics
