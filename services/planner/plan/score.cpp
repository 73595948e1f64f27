#include "services/planner/plan/score.h"

#include "services/base/error.h"
#include "services/planner/learn/search_frame.h"
#include "services/planner/plan/ergodic_metric.h"
#include "services/planner/plan/time_parameterisation.h"

namespace seek::plan {

TrajectoryScore score_trajectory(const learn::Skill& skill, const Eigen::VectorXd& t,
                                 const Eigen::MatrixXd& pose, int coefficients) {
  SEEK_CHECK(t.size() == pose.rows() && t.size() > 0);
  if (pose.cols() != static_cast<Eigen::Index>(skill.motion.size())) {
    throw InputError("trajectory", "has " + std::to_string(pose.cols()) +
                                       " coordinates; the skill has " +
                                       std::to_string(skill.motion.size()));
  }
  if (coefficients < 0 || coefficients > 40)
    throw InputError("coefficients", "must be in 1..40 (0 = the default)");
  TrajectoryScore score;
  score.coefficients =
      coefficients > 0
          ? coefficients
          : default_coefficients_per_dimension(moving_dimension(skill.exploration.mixture));
  score.ergodic_metric = ergodic_metric(skill.exploration.mixture, t, pose, score.coefficients);
  score.duration = t[t.size() - 1] - t[0];
  score.path_length = polyline_length(pose, skill.length_scales());
  return score;
}

TimedTrajectory demonstration_trajectory(const learn::Skill& skill, const Demonstration& demo) {
  require_channels(demo, skill.motion, "as a motion coordinate of the skill");
  const Demonstration frame = learn::to_search_frame(learn::unwrap_rotations(demo));
  TimedTrajectory out{
      frame.t.array() - frame.t[0],
      Eigen::MatrixXd(frame.samples(), static_cast<Eigen::Index>(skill.motion.size()))};
  for (size_t j = 0; j < skill.motion.size(); ++j) {
    out.pose.col(static_cast<Eigen::Index>(j)) = frame.values.col(*frame.column(skill.motion[j]));
  }
  return out;
}

}  // namespace seek::plan
