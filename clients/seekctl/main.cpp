// seekctl: the command-line client of seek.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "clients/seekctl/commands.h"
#include "clients/seekctl/remote.h"
#include "services/base/error.h"

int main(int argc, char** argv) {
  CLI::App app{
      "seekctl: learn search skills from human demonstrations and plan searches with them.\n"
      "Run `seekctl COMMAND --help` for the options of each command.",
      "seekctl"};
  app.require_subcommand(1);
  app.set_version_flag("--version", SEEK_VERSION);
  app.footer("Exit codes: 0 ok, 2 bad input, 1 internal or connection error.");
  app.failure_message([](const CLI::App*, const CLI::Error& error) {
    return "seekctl: error: " + std::string(error.what()) +
           "\nRun with --help for more information.\n";
  });

  seek::cli::Action run;
  seek::cli::add_fit_command(app, run);
  seek::cli::add_plan_command(app, run);
  seek::cli::add_score_command(app, run);
  seek::cli::add_plot_command(app, run);
  seek::cli::add_stats_command(app, run);
  seek::cli::add_robots_command(app, run);
  seek::cli::add_trials_command(app, run);
  seek::cli::add_health_command(app, run);
  seek::cli::add_verify_command(app, run);
  seek::cli::add_refine_command(app, run);
  seek::cli::add_skills_command(app, run);
  seek::cli::add_outcomes_command(app, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : 2;
  }

  try {
    run();
    return 0;
  } catch (const seek::InputError& error) {
    std::fprintf(stderr, "seekctl: error: %s\n", error.what());
    return 2;
  } catch (const seek::cli::RemoteError& error) {
    std::fprintf(stderr, "seekctl: error: %s\n", error.what());
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "seekctl: internal error: %s\n", error.what());
    return 1;
  }
}
