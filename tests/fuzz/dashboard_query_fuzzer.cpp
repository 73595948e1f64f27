// libFuzzer target: the dashboard's query parameters (services/aggregator/dashboard_query.h).
// The input is one value per line for each parameter in turn (a missing line: the parameter
// is absent). Any input becomes requests or throws InputError; a stats request that parses is
// one GetStats accepts, and a trials limit is within its bounds.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>

#include "services/aggregator/dashboard_query.h"
#include "services/aggregator/list_limits.h"
#include "services/base/error.h"
#include "services/records/statistics.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* kNames[] = {"skill",    "planner", "robot", "label",    "family", "samples",
                                 "campaign", "since",   "until", "group_by", "limit"};
  std::map<std::string, std::string> query;
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  std::string line;
  for (const char* name : kNames) {
    if (!std::getline(lines, line)) break;
    if (!line.empty()) query[name] = line;
  }
  const seek::aggregate::QueryParameter get =
      [&](const std::string& name) -> std::optional<std::string> {
    const auto it = query.find(name);
    if (it == query.end()) return std::nullopt;
    return it->second;
  };
  try {
    const seek::v1::StatsRequest stats = seek::aggregate::stats_request_from_query(get);
    seek::records::validate(stats);  // must not throw: it was validated
  } catch (const seek::InputError&) {
  }
  try {
    const seek::v1::ListTrialsRequest trials = seek::aggregate::trials_request_from_query(get);
    if (trials.limit() == 0 || trials.limit() > seek::aggregate::kMaxListLimit) std::abort();
  } catch (const seek::InputError&) {
  }
  return 0;
}
