#pragma once
// Scoring any trajectory against a skill: plans, demonstrations, recordings.

#include <Eigen/Core>

#include "services/demonstration/demonstration.h"
#include "services/planner/learn/skill.h"

namespace seek::plan {

struct TrajectoryScore {
  double ergodic_metric = 0;
  int coefficients = 0;    // per dimension
  double duration = 0;     // s
  double path_length = 0;  // m (scaled)
};

// t from 0, pose in the skill's motion coordinates (search frame).
TrajectoryScore score_trajectory(const learn::Skill& skill, const Eigen::VectorXd& t,
                                 const Eigen::MatrixXd& pose, int coefficients = 0);

struct TimedTrajectory {
  Eigen::VectorXd t;
  Eigen::MatrixXd pose;
};

// A demonstration (or recording) as a trajectory of the skill: its search frame, the skill's
// motion columns, time from 0. Throws InputError naming the demonstration if a column is missing.
TimedTrajectory demonstration_trajectory(const learn::Skill& skill, const Demonstration& demo);

}  // namespace seek::plan
