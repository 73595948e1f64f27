#pragma once
// seekctl's subcommands. Each adds itself to the CLI11 app and sets `run` when chosen.
//
// Exit codes: 0 ok, 2 bad input (a file, an option, a request the server rejected as invalid),
// 1 anything else (an internal error, an unreachable server).

#include <CLI/CLI.hpp>
#include <functional>

namespace seek::cli {

using Action = std::function<void()>;

// A CLI11 check that a number is positive, with a message that says so.
inline const CLI::Validator kPositive(
    [](std::string& text) -> std::string {
      try {
        return std::stod(text) > 0 ? std::string() : "must be positive, got " + text;
      } catch (const std::exception&) {
        return "must be a positive number, got " + text;
      }
    },
    "POSITIVE", "positive");

void add_fit_command(CLI::App& app, Action& run);
void add_plan_command(CLI::App& app, Action& run);
void add_score_command(CLI::App& app, Action& run);
void add_plot_command(CLI::App& app, Action& run);
void add_stats_command(CLI::App& app, Action& run);
void add_health_command(CLI::App& app, Action& run);
void add_robots_command(CLI::App& app, Action& run);
void add_trials_command(CLI::App& app, Action& run);
void add_verify_command(CLI::App& app, Action& run);
void add_refine_command(CLI::App& app, Action& run);
void add_skills_command(CLI::App& app, Action& run);
void add_outcomes_command(CLI::App& app, Action& run);

}  // namespace seek::cli
