// seekctl outcomes: every way a trial can end, its class and what the operator does next, as a
// Markdown table (README "On a real LWR4+" holds its output; a test keeps the two equal).

#include <cstdio>
#include <string>

#include "clients/seekctl/commands.h"
#include "services/records/outcome_classes.h"

namespace seek::cli {
namespace {

void print_outcomes() {
  std::printf("| outcome | class | what it means, and what to do |\n| --- | --- | --- |\n");
  for (const fri::TrialOutcome outcome : records::trial_outcomes()) {
    std::printf("| %s | %s | %s |\n", fri::to_string(outcome),
                records::to_string(records::outcome_class(outcome)),
                records::operator_advice(outcome));
  }
}

}  // namespace

void add_outcomes_command(CLI::App& app, Action& run) {
  CLI::App* outcomes = app.add_subcommand(
      "outcomes",
      "Every outcome a trial can be journalled with, its class (success, failure of the search, "
      "or ended by the system) and what the operator does next, as a Markdown table.");
  outcomes->callback([&run] { run = [] { print_outcomes(); }; });
}

}  // namespace seek::cli
