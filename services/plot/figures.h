#pragma once
// seek's figures, as SVG text: what a skill learned, what a plan will do, and what a trial felt.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "services/planner/learn/skill.h"
#include "services/planner/plan/score.h"
#include "services/planner/plan/search_plan.h"
#include "services/records/catch_map_file.h"
#include "services/records/trace_csv.h"

namespace seek::plot {

// The exploration distribution over the first two motion coordinates (and over x, z too in
// 3-D), its components' 1- and 2-sigma ellipses and the demonstrations in their search
// frames; next to it, the wrench the dynamics model predicts for moving in each direction at
// the demonstrators' median speed. Throws InputError if the skill has fewer than two motion
// coordinates.
std::string skill_figure(const learn::Skill& skill,
                         const std::vector<plan::TimedTrajectory>& demonstrations,
                         const std::vector<std::string>& demonstration_names);

// The plan's path (and TSHIX's sampled points if it kept them) over the skill's exploration
// distribution when given one, with feed-forward force arrows; next to it the feed-forward
// wrench over time.
std::string plan_figure(const plan::SearchPlan& plan, const learn::Skill* skill);

// Measured and superposed forces over time, depth over time, and the tool's path against its
// setpoint.
std::string trace_figure(const records::Trace& trace);

// What a dry run will do, drawn before the arm moves (seek-agent --dry-run): the plan's path over
// the fixture frame with the workspace box and the search frame's origin, and each joint along
// the plan as the walk through the arm found it (kinematics/path_check.h), as a share of its
// range less the margin; a refused plan marks its first waypoint past a limit.
struct DryRunView {
  std::string title;              // "trial 3, plan 5f2c..."
  Eigen::VectorXd t;              // s, a waypoint each
  Eigen::MatrixXd path;           // rows of base x, y (m)
  Eigen::Vector2d origin{0, 0};   // the search frame's origin, base x, y (m)
  Eigen::Vector2d box_min{0, 0};  // the workspace box in x, y (m); infinite sides unbounded
  Eigen::Vector2d box_max{0, 0};
  Eigen::MatrixXd joints;        // rows walked (from the first waypoint) x 7, rad
  std::vector<double> usable;    // per joint: its range less the margin, rad
  Eigen::Index refused_at = -1;  // the waypoint refused, or -1
  std::string verdict;           // what the walk found, in words
};
std::string dry_run_figure(const DryRunView& view);

// One group of trials as seekctl stats counts them.
struct SuccessGroup {
  std::string label;  // the group's key values, e.g. "tshix 300 on"
  unsigned successes = 0, trials = 0;
  double rate = 0, low = 0, high = 0;  // 95 % Wilson interval
  double time_to_success_median = 0;   // s, over the successes
  double time_to_success_p10 = 0, time_to_success_p90 = 0;
};

// Success rate with its 95 % interval per group, and time to success (median, p10-p90) per
// group; the groups in the order given, a colour each.
std::string success_figure(const std::vector<SuccessGroup>& groups, const std::string& title);

// One campaign's trials for a success-against-time curve.
struct TimedGroup {
  std::string label;
  unsigned trials = 0;
  std::vector<double> times_to_success;  // s, one per success
};
// A reference curve of success against time: the bound of optimal search, say.
struct BoundCurve {
  std::string label;
  std::function<double(double)> fraction;  // by time t (s)
};
// The fraction of each group's trials seated by each time, as step curves, and the bounds as
// dashed curves.
std::string success_time_figure(const std::vector<TimedGroup>& groups, const std::string& title,
                                const std::vector<BoundCurve>& bounds = {});

// What the curves of a catch-map figure tell apart.
enum class CatchCurves { kSpeed, kDirection, kAngle };
// P(caught) against the pass's offset from the hole's axis (services/records/catch_map_file.h),
// a panel per pressing force, feed-forward and stiffness across the motion, a curve per speed,
// direction or tool angle; the passes of the other dimensions pooled.
std::string catch_map_figure(const std::vector<records::CatchCell>& cells,
                             CatchCurves curves = CatchCurves::kSpeed);

}  // namespace seek::plot
