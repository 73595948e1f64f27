// seekctl score: the ergodic metric of any plan or demonstration against a skill.

#include <cstdio>
#include <memory>

#include "clients/seekctl/commands.h"
#include "clients/seekctl/documents.h"
#include "clients/seekctl/remote.h"
#include "seek/v1/planner.grpc.pb.h"
#include "services/base/error.h"
#include "services/base/files.h"
#include "services/demonstration/demonstration_csv.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/plan_convert.h"
#include "services/planner/convert/skill_convert.h"
#include "services/planner/plan/score.h"

namespace seek::cli {
namespace {

struct ScoreArguments {
  std::string skill;
  std::vector<std::string> trajectories;
  int coefficients = 0;
  RemoteOptions remote;
};

plan::TrajectoryScore score_remotely(const LoadedSkill& loaded, const std::string& path,
                                     const RemoteOptions& remote, int coefficients) {
  v1::ScoreRequest request;
  *request.mutable_skill() = loaded.message;
  request.set_coefficients(static_cast<std::uint32_t>(coefficients));
  if (is_csv(path)) {
    *request.mutable_demonstration() =
        convert::to_proto(parse_demonstration_csv(read_text_file(path), path));
  } else {
    convert::from_json(read_text_file(path), path, request.mutable_plan());
  }
  const v1::ScoreReply reply =
      call<v1::Planner>(remote, &v1::Planner::Stub::ScorePlan, request, "ScorePlan");
  return {reply.ergodic_metric(), static_cast<int>(reply.coefficients()), reply.duration(),
          reply.path_length()};
}

// A plan JSON, or any CSV with t and the skill's motion columns (a plan CSV or a
// demonstration, which is first put in its search frame).
plan::TimedTrajectory load_trajectory(const std::string& path, const learn::Skill& skill) {
  if (is_csv(path)) {
    return plan::demonstration_trajectory(skill,
                                          parse_demonstration_csv(read_text_file(path), path));
  }
  const plan::SearchPlan plan = load_plan(path);
  if (plan.motion != skill.motion) {
    throw InputError(path + ": plan.motion", "is " + join_channel_names(plan.motion) +
                                                 "; the skill's is " +
                                                 join_channel_names(skill.motion));
  }
  return {plan.t, plan.pose};
}

void run_score(const ScoreArguments& args) {
  const LoadedSkill loaded = load_skill(args.skill);
  const learn::Skill& skill = loaded.skill;
  bool header = false;
  for (const std::string& path : args.trajectories) {
    plan::TrajectoryScore score;
    if (args.remote.remote()) {
      score = score_remotely(loaded, path, args.remote, args.coefficients);
    } else {
      const plan::TimedTrajectory trajectory = load_trajectory(path, skill);
      score = plan::score_trajectory(skill, trajectory.t, trajectory.pose, args.coefficients);
    }
    if (!header) {
      std::printf(
          "ergodic metric against skill %s (%d coefficients per dimension; lower is better)\n",
          skill.id.c_str(), score.coefficients);
      header = true;
    }
    std::printf("  %-48s %10.4g   %7.2f s  %8.1f mm\n", path.c_str(), score.ergodic_metric,
                score.duration, 1000 * score.path_length);
  }
}

}  // namespace

void add_score_command(CLI::App& app, Action& run) {
  auto args = std::make_shared<ScoreArguments>();
  CLI::App* score = app.add_subcommand(
      "score",
      "Ergodic metric of plans or demonstrations against a skill's exploration distribution.");
  score->add_option("skill", args->skill, "Skill JSON")->required();
  score
      ->add_option("trajectories", args->trajectories,
                   "plan.json, plan.csv or demonstration CSVs (t and the skill's motion columns)")
      ->required();
  score->add_option("--coefficients", args->coefficients, "Per dimension; 0 = 10 in 2-D, 8 in 3-D")
      ->capture_default_str();
  add_remote_options(score, args->remote);
  score->callback([&run, args] { run = [args] { run_score(*args); }; });
}

}  // namespace seek::cli
