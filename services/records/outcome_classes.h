#pragma once
// How each trial outcome counts, in one table: the search succeeded, the search itself failed
// (its plans ran out, or a monitor stopped it), or the system ended the trial (link, planner,
// operator, restart). The dashboard colours outcomes by it (served at /api/about), so the page
// does not keep a list of its own.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "services/fri/handshake.h"

namespace seek::records {

enum class OutcomeClass { kSuccess, kSearchFailure, kEnded };

OutcomeClass outcome_class(fri::TrialOutcome outcome);
// "success", "failure", "ended": the dashboard's CSS classes.
const char* to_string(OutcomeClass c);
// Whether success statistics count trials with this outcome: all but a dry run, whose plan ran
// in the air (journalled and listed, not a trial of the search).
// `outcome` is fri::to_string's name, as records carry it; the SQL condition says the same of a
// store's `outcome` column.
bool counts_in_statistics(std::string_view outcome);
std::string statistics_condition();
// Every outcome a trial can end with, in the wire's order.
std::vector<fri::TrialOutcome> trial_outcomes();
// Every outcome a trial can end with (fri::to_string's names), with its class.
std::vector<std::pair<std::string, OutcomeClass>> outcome_classes();

// What an outcome means on the robot, and what the operator does next (seekctl outcomes prints
// the table, README "On a real LWR4+" holds it).
const char* operator_advice(fri::TrialOutcome outcome);

}  // namespace seek::records
