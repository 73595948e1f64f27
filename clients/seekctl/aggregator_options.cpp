#include "clients/seekctl/aggregator_options.h"

#include "services/base/planner_names.h"

namespace seek::cli {

RemoteOptions aggregator_remote() {
  RemoteOptions options;
  options.service = "seek-aggregator";
  return options;
}

void add_aggregator_options(CLI::App* command, RemoteOptions& remote) {
  add_remote_options(command, remote, "seek-aggregator at HOST:PORT", "SEEK_AGGREGATOR");
  command
      ->add_option("--dashboard", remote.dashboard,
                   "Read seek-aggregator's dashboard JSON at HOST:PORT (its --http) instead of\n"
                   "calling gRPC: the same replies")
      ->excludes("--server");
}

void add_trial_filter_options(CLI::App* command, v1::TrialFilter& filter) {
  auto* f = &filter;
  command->add_option_function<std::string>(
      "--skill", [f](const std::string& v) { f->set_skill_id(v); },
      "Only this skill (an id prefix is enough)");
  command->add_option_function<std::string>(
      "--planner", [f](const std::string& v) { f->set_planner(v); },
      "Only this planner: " + planner_name_list());
  command->add_option_function<std::string>(
      "--robot", [f](const std::string& v) { f->set_robot_id(v); }, "Only this robot");
  command->add_option_function<std::uint32_t>(
      "--samples", [f](std::uint32_t v) { f->set_samples(v); },
      "Only TSHIX plans of this many samples");
  command->add_option_function<std::string>(
      "--label", [f](const std::string& v) { f->set_label(v); },
      "Only trials of this label (seek-agent --label)");
  command->add_option_function<std::string>(
      "--skill-family", [f](const std::string& v) { f->set_skill_family(v); },
      "Only trials of agents following this skill family");
  command->add_option_function<std::int64_t>(
      "--campaign", [f](std::int64_t v) { f->set_campaign(v); }, "Only this campaign id");
  command->add_option_function<double>(
      "--since", [f](double v) { f->set_since(v); },
      "Only trials finished at or after this unix time (s)");
  command->add_option_function<double>(
      "--until", [f](double v) { f->set_until(v); },
      "Only trials finished before this unix time (s)");
}

}  // namespace seek::cli
