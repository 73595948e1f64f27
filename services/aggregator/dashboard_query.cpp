#include "services/aggregator/dashboard_query.h"

#include <charconv>
#include <sstream>

#include "services/aggregator/list_limits.h"
#include "services/base/error.h"
#include "services/records/statistics.h"

namespace seek::aggregate {
namespace {

template <class Number>
Number number(const std::string& name, const std::string& text, const char* expected) {
  Number value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size())
    throw InputError(name, std::string("expected ") + expected + ", got '" + text + "'");
  return value;
}

}  // namespace

v1::TrialFilter filter_from_query(const QueryParameter& get) {
  v1::TrialFilter f;
  if (auto v = get("skill")) f.set_skill_id(*v);
  if (auto v = get("planner")) f.set_planner(*v);
  if (auto v = get("robot")) f.set_robot_id(*v);
  if (auto v = get("label")) f.set_label(*v);
  if (auto v = get("family")) f.set_skill_family(*v);
  if (auto v = get("samples"))
    f.set_samples(number<std::uint32_t>("samples", *v, "a whole number"));
  if (auto v = get("campaign"))
    f.set_campaign(number<std::int64_t>("campaign", *v, "a whole number"));
  if (auto v = get("since")) f.set_since(number<double>("since", *v, "unix seconds"));
  if (auto v = get("until")) f.set_until(number<double>("until", *v, "unix seconds"));
  return f;
}

v1::StatsRequest stats_request_from_query(const QueryParameter& get) {
  v1::StatsRequest request;
  *request.mutable_filter() = filter_from_query(get);
  if (auto keys = get("group_by"); keys && !keys->empty()) {
    std::stringstream list(*keys);
    for (std::string key; std::getline(list, key, ',');) request.add_group_by(key);
  }
  records::validate(request);
  return request;
}

v1::ListTrialsRequest trials_request_from_query(const QueryParameter& get) {
  v1::ListTrialsRequest request;
  *request.mutable_filter() = filter_from_query(get);
  std::uint32_t limit = kDefaultListLimit;
  if (auto v = get("limit")) limit = number<std::uint32_t>("limit", *v, "a whole number");
  if (limit == 0 || limit > kMaxListLimit) {
    throw InputError("limit", "expected 1 to " + std::to_string(kMaxListLimit) + ", got " +
                                  std::to_string(limit));
  }
  request.set_limit(limit);
  return request;
}

}  // namespace seek::aggregate
