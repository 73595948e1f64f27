#include "clients/seekctl/dashboard_client.h"

#include <civetweb.h>
#include <google/protobuf/struct.pb.h>

#include <string>
#include <vector>

#include "clients/seekctl/remote.h"
#include "services/base/number_format.h"
#include "services/planner/convert/json.h"

namespace seek::cli {
namespace {

std::string encoded(const std::string& value) {
  std::vector<char> out(3 * value.size() + 1);
  mg_url_encode(value.c_str(), out.data(), out.size());
  return out.data();
}

}  // namespace

std::string filter_query(const v1::TrialFilter& f) {
  std::string query;
  auto add = [&](const char* name, const std::string& value) {
    query += (query.empty() ? "" : "&") + std::string(name) + "=" + encoded(value);
  };
  if (!f.skill_id().empty()) add("skill", f.skill_id());
  if (!f.planner().empty()) add("planner", f.planner());
  if (!f.robot_id().empty()) add("robot", f.robot_id());
  if (!f.label().empty()) add("label", f.label());
  if (!f.skill_family().empty()) add("family", f.skill_family());
  if (f.samples() > 0) add("samples", std::to_string(f.samples()));
  if (f.campaign() != 0) add("campaign", std::to_string(f.campaign()));
  if (f.since() > 0) add("since", format_fixed(f.since(), 6));
  if (f.until() > 0) add("until", format_fixed(f.until(), 6));
  return query;
}

void read_dashboard(const std::string& address, const std::string& path, const std::string& query,
                    double timeout, google::protobuf::Message* reply) {
  static const bool initialised = mg_init_library(0) != 0;
  (void)initialised;
  const auto colon = address.rfind(':');
  const std::string host = colon == std::string::npos ? address : address.substr(0, colon);
  const int port = colon == std::string::npos ? 80 : std::atoi(address.c_str() + colon + 1);
  char error[256] = "";
  mg_connection* connection = mg_connect_client(host.c_str(), port, 0, error, sizeof error);
  if (connection == nullptr) {
    throw RemoteError("cannot reach seek-aggregator's dashboard at " + address + " (" + error +
                      "); is it running with --http?");
  }
  const std::string target = path + (query.empty() ? "" : "?" + query);
  mg_printf(connection, "GET %s HTTP/1.0\r\nHost: %s\r\n\r\n", target.c_str(), address.c_str());
  std::string body;
  int status = 0;
  if (mg_get_response(connection, error, sizeof error, static_cast<int>(timeout * 1000)) >= 0) {
    status = mg_get_response_info(connection)->status_code;
    char buffer[8192];
    for (int n; (n = mg_read(connection, buffer, sizeof buffer)) > 0;)
      body.append(buffer, static_cast<std::size_t>(n));
  }
  mg_close_connection(connection);
  if (status == 0) {
    throw RemoteError("seek-aggregator's dashboard at " + address + " did not answer " + target +
                      " (" + error + ")");
  }
  if (status != 200) {
    google::protobuf::Struct problem;
    std::string message = body;
    try {
      convert::from_json(body, "the dashboard's reply", &problem);
      message = problem.fields().at("error").string_value();
    } catch (const std::exception&) {
      // not JSON: the body as it came
    }
    throw RemoteError("seek-aggregator's dashboard answered " + std::to_string(status) + " to " +
                      target + ": " + message);
  }
  convert::from_json(body, "http://" + address + target, reply);
}

}  // namespace seek::cli
