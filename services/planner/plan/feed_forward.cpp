#include "services/planner/plan/feed_forward.h"

#include "services/planner/learn/gaussian.h"

namespace seek::plan {

Eigen::MatrixXd feed_forward_wrench(const learn::Skill& skill, const Eigen::VectorXd& t,
                                    const Eigen::MatrixXd& pose) {
  const auto m = static_cast<Eigen::Index>(skill.wrench.size());
  Eigen::MatrixXd wrench = Eigen::MatrixXd::Zero(pose.rows(), m);
  if (skill.dynamics.empty() || m == 0) return wrench;
  const auto d = static_cast<Eigen::Index>(skill.motion.size());
  // Planned velocities, one row per waypoint; zero at the last.
  Eigen::MatrixXd velocity = Eigen::MatrixXd::Zero(pose.rows(), d);
  for (Eigen::Index i = 0; i + 1 < pose.rows(); ++i) {
    velocity.row(i) = (pose.row(i + 1) - pose.row(i)) / (t[i + 1] - t[i]);
  }
  if (skill.dynamics.joint.components.size() == 1) {
    // One Gaussian: the conditional mean is affine in v, for all waypoints at once.
    const learn::GaussianConditional conditional(skill.dynamics.joint.components[0], d);
    const Eigen::VectorXd offset = conditional.mean(Eigen::VectorXd::Zero(d));
    wrench = velocity * conditional.gain().transpose();
    wrench.rowwise() += offset.transpose();
    return wrench;
  }
  const learn::GaussianMixtureRegression regression(skill.dynamics.joint, d);
  for (Eigen::Index i = 0; i < pose.rows(); ++i) {
    wrench.row(i) = regression.mean(velocity.row(i).transpose()).transpose();
  }
  return wrench;
}

}  // namespace seek::plan
