// seekctl plot: SVG figures of a skill, a plan, a traced trial or seek-sim's catch map.

#include <cstdio>
#include <memory>

#include "clients/seekctl/commands.h"
#include "clients/seekctl/documents.h"
#include "services/base/csv_table.h"
#include "services/base/error.h"
#include "services/base/files.h"
#include "services/demonstration/demonstration_csv.h"
#include "services/plot/figures.h"
#include "services/records/catch_map_file.h"

namespace seek::cli {
namespace {

struct PlotArguments {
  std::string input;
  std::vector<std::string> demonstrations;
  std::string skill;
  std::string output;
  std::string by = "speed";  // catch-map: what the curves tell apart
};

void write_figure(const std::string& output, const std::string& svg, const std::string& what) {
  write_text_file(output, svg);
  std::printf("%s: %s\n", what.c_str(), output.c_str());
}

void plot_skill(const PlotArguments& args) {
  const LoadedSkill loaded = load_skill(args.input);
  std::vector<plan::TimedTrajectory> demos;
  for (const std::string& path : args.demonstrations) {
    demos.push_back(plan::demonstration_trajectory(
        loaded.skill, parse_demonstration_csv(read_text_file(path), path)));
  }
  write_figure(args.output, plot::skill_figure(loaded.skill, demos, args.demonstrations),
               "skill figure");
}

void plot_plan(const PlotArguments& args) {
  if (is_csv(args.input)) {
    throw InputError(
        args.input,
        "plot plan reads plan.json (seek.v1.SearchPlan, with its statistics); write one with "
        "seekctl plan ... -o plan.json");
  }
  const plan::SearchPlan plan = load_plan(args.input);
  std::unique_ptr<LoadedSkill> skill;
  if (!args.skill.empty()) {
    skill = std::make_unique<LoadedSkill>(load_skill(args.skill));
    if (skill->skill.id != plan.skill_id) {
      throw InputError("--skill", args.skill + " is skill " + skill->skill.id +
                                      "; the plan was made from " + plan.skill_id +
                                      " (give that skill, or none)");
    }
  }
  write_figure(args.output, plot::plan_figure(plan, skill ? &skill->skill : nullptr),
               "plan figure");
}

void plot_catch_map(const PlotArguments& args) {
  const std::vector<records::CatchCell> cells =
      records::parse_catch_map(read_text_file(args.input), args.input);
  const plot::CatchCurves curves = args.by == "direction" ? plot::CatchCurves::kDirection
                                   : args.by == "angle"   ? plot::CatchCurves::kAngle
                                                          : plot::CatchCurves::kSpeed;
  write_figure(args.output, plot::catch_map_figure(cells, curves), "catch map figure");
}

void plot_trace(const PlotArguments& args) {
  write_figure(args.output,
               plot::trace_figure(records::parse_trace_csv(read_text_file(args.input), args.input)),
               "trace figure");
}

}  // namespace

void add_plot_command(CLI::App& app, Action& run) {
  CLI::App* plot = app.add_subcommand(
      "plot", "SVG figures: what a skill learned, what a plan does, what a trial felt.");
  plot->require_subcommand(1);

  auto skill_args = std::make_shared<PlotArguments>();
  CLI::App* skill = plot->add_subcommand("skill",
                                         "The exploration distribution with the demonstrations "
                                         "over it, and the predicted wrench per direction.");
  skill->add_option("skill", skill_args->input, "Skill JSON")->required()->check(CLI::ExistingFile);
  skill
      ->add_option("--demos", skill_args->demonstrations,
                   "Demonstration CSVs to draw (in their search frames)")
      ->check(CLI::ExistingFile);
  skill->add_option("-o,--output", skill_args->output, "SVG file to write")->required();
  skill->callback([&run, skill_args] { run = [skill_args] { plot_skill(*skill_args); }; });

  auto plan_args = std::make_shared<PlotArguments>();
  CLI::App* plan = plot->add_subcommand("plan",
                                        "The search path (and sampled points) over the skill, with "
                                        "feed-forward arrows and wrench over time.");
  plan->add_option("plan", plan_args->input,
                   "plan.json (from seekctl plan -o plan.json, or seek-agent --keep-plans)")
      ->required()
      ->check(CLI::ExistingFile);
  plan->add_option("--skill", plan_args->skill,
                   "The plan's skill JSON, to draw its exploration distribution")
      ->check(CLI::ExistingFile);
  plan->add_option("-o,--output", plan_args->output, "SVG file to write")->required();
  plan->callback([&run, plan_args] { run = [plan_args] { plot_plan(*plan_args); }; });

  auto trace_args = std::make_shared<PlotArguments>();
  CLI::App* trace = plot->add_subcommand(
      "trace",
      "Forces, depth and path of one trial, from seek-agent --trace (or a flight record).");
  trace->add_option("trace", trace_args->input, "trace_*.csv or flight_*.csv")
      ->required()
      ->check(CLI::ExistingFile);
  trace->add_option("-o,--output", trace_args->output, "SVG file to write")->required();
  trace->callback([&run, trace_args] { run = [trace_args] { plot_trace(*trace_args); }; });

  auto catch_args = std::make_shared<PlotArguments>();
  CLI::App* catch_map = plot->add_subcommand(
      "catch-map", "P(seated) of passes over the hole, from seek-sim --catch-map's CSV.");
  catch_map->add_option("csv", catch_args->input, "The catch map CSV")
      ->required()
      ->check(CLI::ExistingFile);
  catch_map->add_option("-o,--output", catch_args->output, "SVG file to write")->required();
  catch_map
      ->add_option("--by", catch_args->by,
                   "What the curves tell apart: speed, direction (does the direction of a pass "
                   "matter?) or angle (the socket's plug turned from the socket)")
      ->check(CLI::IsMember({"speed", "direction", "angle"}))
      ->capture_default_str();
  catch_map->callback([&run, catch_args] { run = [catch_args] { plot_catch_map(*catch_args); }; });
}

}  // namespace seek::cli
