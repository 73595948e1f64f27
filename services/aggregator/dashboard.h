#pragma once
// seek-aggregator's dashboard: a page for people running a fleet, and the same data as JSON.
//
//   /                     the page (HTML, CSS and script embedded in the binary: no CDN, no
//                         framework, works offline); it follows /api/events and reads the
//                         JSON below when the fleet has news (/?snapshot: once, then not)
//   /api/events           server-sent events: `fleet` with the robots (as /api/robots) and the
//                         newest stored trial, at once and then whenever they change (read
//                         once a second, for every page by one thread)
//   /api/robots           ListRobots as JSON: alive, current trial, phase, link, last outcome
//   /api/stats            GetStats as JSON; ?group_by=planner,samples and the TrialFilter
//                         fields as parameters (skill, planner, robot, samples, campaign, label,
//                         family, since, until)
//   /api/trials           ListTrials as JSON, newest first; ?limit= and the same filters
//   /trials/ID/trace.svg  the trial's trace figure, from the agents' trace folder (--traces)
//
// JSON is protobuf's JSON mapping with the proto field names, so what seekctl and gRPC clients
// see is what the page sees. A bad parameter is 400 with {"error": "..."} naming it; a store
// that cannot be read is 503. Served by cpp-httplib on its own threads: HTTPS with the
// aggregator's certificate when it has one, and then, given the fleet's client CA, only to
// clients with a certificate it signed whom the access list lets read (`statistics`): 401
// without a certificate, 403 for one the list does not admit.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "seek/v1/aggregator.pb.h"
#include "services/aggregator/trial_store.h"
#include "services/rpc/access_list.h"

namespace httplib {
class Server;
}

namespace seek::aggregate {

struct DashboardTls {
  std::string certificate_pem, private_key_pem;  // the server's
  std::string client_ca_pem;                     // set: clients must present a certificate
};

struct DashboardOptions {
  std::string listen;  // HOST:PORT; port 0 picks one
  std::string traces;  // the agents' trace folder (trace_<trial>.csv); empty: no trace figures
  std::optional<DashboardTls> tls;  // unset: plaintext
  // Who may read (needs client certificates); null: every client TLS admitted.
  std::shared_ptr<const rpc::AccessList> access_list;
};

class Dashboard {
 public:
  using RobotsSource = std::function<std::vector<v1::RobotStatus>()>;
  // Starts serving. Throws std::runtime_error naming the address and what to do.
  Dashboard(const DashboardOptions& options, const TrialStore& store, RobotsSource robots);
  ~Dashboard();
  Dashboard(const Dashboard&) = delete;
  Dashboard& operator=(const Dashboard&) = delete;

  // Requests served at once; each open page holds one for its event stream.
  static constexpr std::size_t kWorkers = 32;

  // HOST:PORT it listens on (the port it bound when asked for 0).
  const std::string& address() const { return address_; }

 private:
  struct Handlers;  // the routes and what they read
  std::unique_ptr<Handlers> handlers_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::string address_;
};

}  // namespace seek::aggregate
