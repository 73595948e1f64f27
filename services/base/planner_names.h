#pragma once
// The planners by name: the one table that the command lines, the agent's configuration, the
// trial records and the statistics share. The core's PlannerOptions variant holds its
// alternatives in this order, and the names are the field names of seek.v1.PlanOptions' oneof
// `planner` (tests pin both).

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace seek {

enum class PlannerKind { kTshix, kErgodic, kSpiral, kRandomWalk, kCoverage };

inline constexpr std::array<std::string_view, 5> kPlannerNames = {"tshix", "ergodic", "spiral",
                                                                  "random_walk", "coverage"};

// What each planner is, in the names' order: the help texts are made from these.
inline constexpr std::array<std::string_view, kPlannerNames.size()> kPlannerSummaries = {
    "the paper's sampled itinerary, smoothed (Sec. III-B-1)",
    "the paper's ergodic control (SMC, PTO or direct)",
    "an Archimedean spiral from the start (a baseline)",
    "a random walk from the start (a baseline)",
    "stadium offset curves at a sweep width, to the distribution's ellipse"};

// TSHIX's samples per plan when a request leaves them out. A record's planner options may leave
// them unset (records older than the agent's filled-in defaults); every reader takes this one.
inline constexpr int kDefaultTshixSamples = 300;

std::string_view planner_name(PlannerKind kind);
// nullopt for a name not in the table.
std::optional<PlannerKind> planner_kind(std::string_view name);
// "tshix, ergodic, spiral, random_walk, coverage": for help texts and error messages.
std::string planner_name_list();
// "tshix: ...; ergodic: ...; ...": each planner with its summary, for --help.
std::string planner_summary_list();
// The names as strings: what CLI::IsMember takes.
std::vector<std::string> planner_names();

}  // namespace seek
