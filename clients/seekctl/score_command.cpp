// seekctl score: the ergodic metric of any plan or demonstration against a skill.

#include <cstdio>
#include <memory>

#include "clients/seekctl/commands.h"
#include "clients/seekctl/documents.h"
#include "clients/seekctl/files.h"
#include "services/planner/common/error.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/plan_convert.h"
#include "services/planner/learn/demonstration_csv.h"
#include "services/planner/learn/search_frame.h"
#include "services/planner/plan/ergodic_metric.h"
#include "services/planner/plan/time_parameterisation.h"

namespace seek::cli {
namespace {

struct ScoreArguments {
  std::string skill;
  std::vector<std::string> trajectories;
  int coefficients = 0;
};

struct Timed {
  Eigen::VectorXd t;
  Eigen::MatrixXd pose;  // the skill's motion coordinates, search frame
};

// A plan JSON, or any CSV with t and the skill's motion columns (a plan CSV or a
// demonstration, which is first put in its search frame).
Timed load_trajectory(const std::string& path, const learn::Skill& skill) {
  if (is_csv(path)) {
    const learn::Demonstration demo =
        learn::to_search_frame(learn::unwrap_rotations(learn::parse_demonstration_csv(read_text_file(path), path)));
    learn::require_channels(demo, skill.motion, "as a motion coordinate of the skill");
    Timed out{demo.t.array() - demo.t[0], Eigen::MatrixXd(demo.samples(), static_cast<Eigen::Index>(skill.motion.size()))};
    for (size_t j = 0; j < skill.motion.size(); ++j) {
      out.pose.col(static_cast<Eigen::Index>(j)) = demo.values.col(*demo.column(skill.motion[j]));
    }
    return out;
  }
  v1::SearchPlan message;
  convert::from_json(read_text_file(path), path, &message);
  plan::SearchPlan plan;
  try {
    plan = convert::from_proto(message, "plan");
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.where(), e.detail());
  }
  if (plan.motion != skill.motion) {
    throw InputError(path + ": plan.motion", "is " + join_channel_names(plan.motion) + "; the skill's is " +
                                                 join_channel_names(skill.motion));
  }
  return {plan.t, plan.pose};
}

void run_score(const ScoreArguments& args) {
  const LoadedSkill loaded = load_skill(args.skill);
  const learn::Skill& skill = loaded.skill;
  const int moving = plan::moving_dimension(skill.exploration.mixture);
  const int k = args.coefficients > 0 ? args.coefficients : plan::default_coefficients_per_dimension(moving);
  std::printf("ergodic metric against skill %s (%d coefficients per dimension, %d moving coordinates; lower "
              "is better)\n",
              skill.id.c_str(), k, moving);
  for (const std::string& path : args.trajectories) {
    const Timed timed = load_trajectory(path, skill);
    const double metric = plan::ergodic_metric(skill.exploration.mixture, timed.t, timed.pose, k);
    std::printf("  %-48s %10.4g   %7.2f s  %8.1f mm\n", path.c_str(), metric, timed.t[timed.t.size() - 1],
                1000 * plan::polyline_length(timed.pose, skill.length_scales()));
  }
}

}  // namespace

void add_score_command(CLI::App& app, Action& run) {
  auto args = std::make_shared<ScoreArguments>();
  CLI::App* score = app.add_subcommand(
      "score", "Ergodic metric of plans or demonstrations against a skill's exploration distribution.");
  score->add_option("skill", args->skill, "Skill JSON")->required();
  score->add_option("trajectories", args->trajectories,
                    "plan.json, plan.csv or demonstration CSVs (t and the skill's motion columns)")
      ->required();
  score->add_option("--coefficients", args->coefficients, "Per dimension; 0 = 10 in 2-D, 8 in 3-D")
      ->capture_default_str();
  score->callback([&run, args] { run = [args] { run_score(*args); }; });
}

}  // namespace seek::cli
