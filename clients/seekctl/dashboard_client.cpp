#include "clients/seekctl/dashboard_client.h"

#include <google/protobuf/struct.pb.h>

#include <csignal>
#include <string>
#include <vector>

#include "clients/seekctl/remote.h"
#include "services/base/number_format.h"
#include "services/planner/convert/json.h"

// Last: it includes <resolv.h>, whose _res macro breaks Eigen's headers included after it.
#include <httplib.h>  // NOLINT(llvm-include-order)

namespace seek::cli {
namespace {

std::string failure(httplib::Error error) {
  switch (error) {
    case httplib::Error::Connection:
      return "no connection";
    case httplib::Error::Read:
    case httplib::Error::Write:
      return "the connection closed mid-request";
    case httplib::Error::SSLConnection:
      return "the TLS handshake failed: the server may want a client certificate";
    case httplib::Error::SSLLoadingCerts:
      return "the TLS files do not load";
    case httplib::Error::SSLServerVerification:
      return "the server's certificate does not verify against --tls-ca";
    default:
      return httplib::to_string(error);
  }
}

}  // namespace

std::string filter_query(const v1::TrialFilter& f) {
  httplib::Params params;
  auto add = [&](const char* name, const std::string& value) { params.emplace(name, value); };
  if (!f.skill_id().empty()) add("skill", f.skill_id());
  if (!f.planner().empty()) add("planner", f.planner());
  if (!f.robot_id().empty()) add("robot", f.robot_id());
  if (!f.label().empty()) add("label", f.label());
  if (!f.skill_family().empty()) add("family", f.skill_family());
  if (f.samples() > 0) add("samples", std::to_string(f.samples()));
  if (f.campaign() != 0) add("campaign", std::to_string(f.campaign()));
  if (f.since() > 0) add("since", format_fixed(f.since(), 6));
  if (f.until() > 0) add("until", format_fixed(f.until(), 6));
  const std::string query = httplib::append_query_params("", params);  // "?a=1&b=2", encoded
  return query.empty() ? query : query.substr(1);
}

void read_dashboard(const RemoteOptions& options, const std::string& path, const std::string& query,
                    google::protobuf::Message* reply) {
  // With --tls-ca the dashboard is HTTPS, as the aggregator serves it with --tls-cert.
  const bool tls = !options.tls_ca.empty();
  // A server that refuses the handshake closes the socket: OpenSSL's write(2) to it would raise
  // SIGPIPE and end seekctl without a word.
  std::signal(SIGPIPE, SIG_IGN);
  const std::string origin = (tls ? "https://" : "http://") + options.dashboard;
  httplib::Client client(origin, options.tls_cert, options.tls_key);
  if (tls) client.set_ca_cert_path(options.tls_ca.c_str());
  const auto seconds = static_cast<time_t>(options.timeout);
  const auto micros = static_cast<time_t>((options.timeout - static_cast<double>(seconds)) * 1e6);
  client.set_connection_timeout(seconds, micros);
  client.set_read_timeout(seconds, micros);
  const std::string target = path + (query.empty() ? "" : "?" + query);
  const httplib::Result result = client.Get(target);
  if (!result) {
    throw RemoteError("cannot read " + origin + target + " (" + failure(result.error()) +
                      "); is seek-aggregator running with --http" +
                      (tls ? ", and do --tls-ca, --tls-cert and --tls-key fit it?" : "?"));
  }
  if (result->status != 200) {
    google::protobuf::Struct problem;
    std::string message = result->body;
    try {
      convert::from_json(result->body, "the dashboard's reply", &problem);
      message = problem.fields().at("error").string_value();
    } catch (const std::exception&) {
      // not JSON: the body as it came
    }
    throw RemoteError("seek-aggregator's dashboard answered " + std::to_string(result->status) +
                      " to " + target + ": " + message);
  }
  convert::from_json(result->body, origin + target, reply);
}

}  // namespace seek::cli
