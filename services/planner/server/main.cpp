// seek-planner: the stateless gRPC planning service.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "services/planner/server/planner_server.h"
#include "services/rpc/host_flags.h"

int main(int argc, char** argv) {
  CLI::App app{
      "seek-planner: the stateless gRPC planning service of seek (fit, plan, score).\n"
      "Health checking (grpc.health.v1) and server reflection are on; metrics are Prometheus text.",
      "seek-planner"};
  seek::server::ServerOptions options;
  seek::rpc::HostFlags flags;
  seek::rpc::add_host_flags(app, options, flags, "SEEK_PLANNER", "127.0.0.1:50051",
                            "127.0.0.1:9464");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  using seek::server::PlannerServer;
  return seek::rpc::serve<PlannerServer>(
      "seek-planner", options, flags, [&] { return std::make_unique<PlannerServer>(options); },
      [&](PlannerServer& server) {
        spdlog::info("seek-planner listening on {} ({}{}); health and reflection on; metrics {}",
                     server.address(), flags.tls_cert.empty() ? "plaintext" : "TLS",
                     flags.tls_client_ca.empty() ? "" : ", client certificates required",
                     options.metrics_listen.empty()
                         ? "off"
                         : "on http://" + server.metrics_address() + "/metrics");
      });
}
