#pragma once
// The feed-forward wrench of every waypoint (paper Sec. III-C and III-D): the action wrench the
// dynamics model predicts for the planned motion, a* = E[a | v = v*] (eq. 5; GMR for mixtures),
// with v* the waypoint's velocity (s_{i+1} - s_i) / (t_{i+1} - t_i) and zero at the last one.

#include <Eigen/Core>

#include "services/planner/learn/skill.h"

namespace seek::plan {

// One row per waypoint, Skill::wrench order. A skill without a dynamics model gives zeros.
Eigen::MatrixXd feed_forward_wrench(const learn::Skill& skill, const Eigen::VectorXd& t,
                                    const Eigen::MatrixXd& pose);

}  // namespace seek::plan
