// seek-aggregator: the fleet's trial outcomes over Cyclone DDS into SQLite or PostgreSQL,
// exactly once, and success statistics over gRPC.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "services/aggregator/aggregator_server.h"
#include "services/aggregator/trial_store.h"
#include "services/rpc/host_flags.h"
#include "services/telemetry/fleet_flags.h"

namespace {

int check_store_rollups(const std::string& database) {
  if (!seek::aggregate::is_postgresql_uri(database) && !std::filesystem::exists(database)) {
    std::fprintf(stderr,
                 "seek-aggregator: error: --check-rollups: there is no store %s to check; give "
                 "--db the aggregator's SQLite file or PostgreSQL URI\n",
                 database.c_str());
    return 3;
  }
  try {
    const auto store = seek::aggregate::open_trial_store(database);
    const std::int64_t trials = store->count();
    const seek::aggregate::RollupCheck check = store->check_rollups();
    if (check.agreed()) {
      std::printf(
          "seek-aggregator: the rollups of %s agree with its %lld trial(s): %lld hour "
          "row(s), %lld value row(s)\n",
          store->name().c_str(), static_cast<long long>(trials),
          static_cast<long long>(check.hour_rows), static_cast<long long>(check.value_rows));
      return 0;
    }
    std::printf(
        "seek-aggregator: the rollups of %s disagreed with its %lld trial(s) in %lld hour "
        "row(s) and %lld value row(s): rebuilt from the trials, now %lld hour row(s) and "
        "%lld value row(s)\n",
        store->name().c_str(), static_cast<long long>(trials),
        static_cast<long long>(check.hour_rows_wrong),
        static_cast<long long>(check.value_rows_wrong), static_cast<long long>(check.hour_rows),
        static_cast<long long>(check.value_rows));
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seek-aggregator: error: --check-rollups: %s\n", e.what());
    return 3;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "seek-aggregator: every trial outcome of a fleet, counted once, and success statistics.\n"
      "Subscribes to the fleet's DDS telemetry (TrialOutcome, RobotState, AgentStatus), stores "
      "outcomes\n"
      "in SQLite (WAL, synchronous=FULL) or PostgreSQL (shared by several aggregators), each\n"
      "acknowledged to its agent only once committed, and serves\n"
      "seek.v1.Aggregator (GetStats, ListTrials, ListRobots) with health checking and reflection.",
      "seek-aggregator"};
  seek::aggregate::AggregatorOptions options;
  seek::rpc::HostFlags flags;
  seek::rpc::add_host_flags(app, options, flags, "SEEK_AGGREGATOR", "127.0.0.1:50052",
                            "127.0.0.1:9465");
  app.add_option("--db", options.database,
                 "The trial store: a SQLite file (created if missing) or a PostgreSQL URI,\n"
                 "postgresql://USER[:PASSWORD]@HOST[:PORT]/DATABASE (migrated at start). A\n"
                 "replicated store names every node, HOST1:PORT1,HOST2:PORT2, with\n"
                 "?target_session_attrs=read-write: the primary is found, and found again after\n"
                 "a failover. TLS: &sslmode=verify-full&sslrootcert=CA.pem")
      ->envname("SEEK_AGGREGATOR_DB")
      ->capture_default_str();
  app.add_option("--id", options.listener.aggregator_id,
                 "This aggregator's name in acknowledgements")
      ->capture_default_str();
  app.add_option("--http", options.dashboard.listen,
                 "Serve the dashboard and its JSON (/api/robots, /api/stats, /api/trials) on\n"
                 "HOST:PORT, or on 127.0.0.1:PORT given a port alone; off by default. With\n"
                 "--tls-cert it is HTTPS, for clients the access list lets read (statistics);\n"
                 "without, plaintext on loopback only")
      ->envname("SEEK_AGGREGATOR_HTTP");
  app.add_option("--traces", options.dashboard.traces,
                 "The agents' trace folder (seek-agent --trace): the dashboard draws a trial's\n"
                 "trace figure from it")
      ->check(CLI::ExistingDirectory);
  bool check_rollups = false;
  app.add_flag("--check-rollups", check_rollups,
               "Check the store's hourly rollups (what statistics read) against its stored\n"
               "trials, rebuild them if they disagree, and exit without serving: 0 they agreed,\n"
               "1 they disagreed and were rebuilt, 3 the store could not be checked. Safe beside\n"
               "running aggregators: their inserts wait for the check's transaction (on SQLite\n"
               "up to its 5 s busy timeout, after which the batch is sent again)");
  seek::telemetry::add_fleet_flags(app, options.listener.fleet);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (check_rollups) return check_store_rollups(options.database);
  if (!options.dashboard.listen.empty() &&
      options.dashboard.listen.find(':') == std::string::npos) {
    options.dashboard.listen = "127.0.0.1:" + options.dashboard.listen;
  }
  // Plaintext shows the fleet to whoever can reach the port: only on loopback. With --tls-cert
  // the dashboard is HTTPS (and, with --tls-client-ca, for the access list's readers only).
  const std::string& http = options.dashboard.listen;
  const bool loopback = http.rfind("127.", 0) == 0 || http.rfind("localhost:", 0) == 0 ||
                        http.rfind("[::1]:", 0) == 0;
  if (flags.tls_cert.empty() && !http.empty() && !loopback) {
    std::fprintf(stderr,
                 "seek-aggregator: error: --http %s: without --tls-cert the dashboard is "
                 "plaintext HTTP and is served on loopback only; give --tls-cert and --tls-key "
                 "(and --tls-client-ca) to serve it over HTTPS, or use --http 127.0.0.1:PORT\n",
                 http.c_str());
    return 2;
  }
  using seek::aggregate::AggregatorServer;
  return seek::rpc::serve<AggregatorServer>(
      "seek-aggregator", options, flags,
      [&] { return std::make_unique<AggregatorServer>(options); },
      [&](AggregatorServer& server) {
        spdlog::info(
            "seek-aggregator listening on {}; fleet '{}' in DDS domain {}; {} trial(s) in {}; "
            "metrics {}; dashboard {}",
            server.address(), options.listener.fleet.fleet, options.listener.fleet.domain,
            server.store().count(), server.store().name(),
            options.metrics_listen.empty() ? "off"
                                           : "on http://" + server.metrics_address() + "/metrics",
            server.dashboard_address().empty()
                ? "off"
                : "on " + std::string(flags.tls_cert.empty() ? "http" : "https") + "://" +
                      server.dashboard_address() + "/");
      });
}
