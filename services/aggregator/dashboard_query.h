#pragma once
// The dashboard's query parameters (dashboard.h) as the requests they stand for. A parameter is
// looked up with `get`, which returns its decoded value or nullopt when the query lacks it.
// Throws InputError naming the parameter (a bad number, an unknown group key, a limit out of
// range).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "seek/v1/aggregator.pb.h"

namespace seek::aggregate {

using QueryParameter = std::function<std::optional<std::string>(const std::string&)>;

// skill, planner, robot, label, family, samples, campaign, since, until.
v1::TrialFilter filter_from_query(const QueryParameter& get);
// The filter and group_by=key,key,... (validated as GetStats validates it).
v1::StatsRequest stats_request_from_query(const QueryParameter& get);
// The filter and limit= (1 to kMaxListLimit, kDefaultListLimit when absent).
v1::ListTrialsRequest trials_request_from_query(const QueryParameter& get);

}  // namespace seek::aggregate
