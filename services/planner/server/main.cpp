// seek-planner: the stateless gRPC planning service.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <thread>

#include "services/host/host_flags.h"
#include "services/planner/common/error.h"
#include "services/planner/server/planner_server.h"

int main(int argc, char** argv) {
  CLI::App app{"seek-planner: the stateless gRPC planning service of seek (fit, plan, score).\n"
               "Health checking (grpc.health.v1) and server reflection are on; metrics are Prometheus text.",
               "seek-planner"};
  seek::server::ServerOptions options;
  seek::host::HostFlags flags;
  seek::host::add_host_flags(app, options, flags, "SEEK_PLANNER", "127.0.0.1:50051", "127.0.0.1:9464");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  const sigset_t signals = seek::host::block_termination_signals();
  std::unique_ptr<seek::server::PlannerServer> server;
  try {
    seek::host::apply_host_flags(options, flags);
    server = std::make_unique<seek::server::PlannerServer>(options);
  } catch (const seek::InputError& e) {
    std::fprintf(stderr, "seek-planner: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seek-planner: error: %s\n", e.what());
    return 1;
  }
  spdlog::info("seek-planner listening on {} ({}{}); health and reflection on; metrics {}", server->address(),
               flags.tls_cert.empty() ? "plaintext" : "TLS",
               flags.tls_client_ca.empty() ? "" : ", client certificates required",
               options.metrics_listen.empty() ? "off" : "on http://" + server->metrics_address() + "/metrics");
  std::thread watcher([&] {
    seek::host::wait_for_termination(signals, flags.grace_seconds, [&] {
      server->shutdown(std::chrono::milliseconds(static_cast<long>(flags.grace_seconds * 1000)));
    });
  });
  server->wait();
  watcher.join();
  spdlog::info("seek-planner stopped");
  return 0;
}
