#pragma once
// seek-agent's options, each written once: its configuration key (a field of
// seek.v1.AgentConfig), its flag, its default, its range and its help. The command line, the
// defaults settle() fills in, the range checks and --help are all generated from this table.
//
// A number left at 0 in the configuration (or unset, where its field has presence) takes its
// default; one that is set must lie in its range. A flag, when given, overrides its key.

#include <CLI/CLI.hpp>
#include <deque>
#include <string>
#include <vector>

#include "seek/v1/agent.pb.h"

namespace seek::agent {

struct AgentOption {
  std::string key;   // the AgentConfig field, dotted: "trial.force_limit"
  std::string flag;  // "--force-limit"; empty: the configuration file only
  std::string group;
  std::string help;
  // Numbers. `fallback` NaN: settle() derives the default, as `derived` says; low < high: the
  // range a set value must lie in.
  double fallback = 0;
  double low = 0, high = 0;
  std::string unit;
  std::string derived;
  // Text: the default of an empty field, and the values allowed (none: any).
  std::string text_fallback;
  std::vector<std::string> choices;
  // A bool key's flag sets it to this (--no-reflex sets reflex.disabled true).
  bool sets = true;

  bool ranged() const { return low < high; }
};

// The table, in the order of --help.
const std::vector<AgentOption>& agent_options();

// The option of a key; throws std::out_of_range for a key the table does not hold.
const AgentOption& agent_option(const std::string& key);

// Where the command line's values land until they are applied over the configuration file.
class OptionFlags {
 public:
  // Adds one CLI11 option per table row with a flag, in its group, its help closed by the
  // default, the range and the key it sets.
  void add_to(CLI::App& app);
  // The flags given, over the configuration file's values.
  void apply(v1::AgentConfig& config) const;

 private:
  struct Bound {
    const AgentOption* option = nullptr;
    CLI::Option* cli = nullptr;
    std::string text;
    bool on = false;
  };
  std::deque<Bound> bound_;  // CLI11 holds references into it: it never moves
};

// Fills every tabled default and checks every ranged value; InputError names the key and its
// range. What depends on other keys or on the skill is settle()'s.
void fill_defaults_and_check(v1::AgentConfig& config);

}  // namespace seek::agent
