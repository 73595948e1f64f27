// seekctl health: the grpc.health.v1 status of a seek service (seek-planner, seek-aggregator).

#include <cstdio>
#include <memory>

#include "clients/seekctl/commands.h"
#include "clients/seekctl/remote.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace seek::cli {
namespace {

struct HealthArguments {
  RemoteOptions remote;
  std::string service;  // empty: the whole server, whichever seek program it is
};

void run_health(const HealthArguments& args) {
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(args.service);
  const auto reply = call<grpc::health::v1::Health>(
      args.remote, &grpc::health::v1::Health::Stub::Check, request, "Check");
  const auto name = grpc::health::v1::HealthCheckResponse::ServingStatus_Name(reply.status());
  std::printf("%s %s: %s\n", args.remote.server.c_str(),
              args.service.empty() ? "(server)" : args.service.c_str(), name.c_str());
  if (reply.status() != grpc::health::v1::HealthCheckResponse::SERVING) {
    throw RemoteError((args.service.empty() ? std::string("the server") : args.service) + " is " +
                      name + " at " + args.remote.server);
  }
}

}  // namespace

void add_health_command(CLI::App& app, Action& run) {
  auto args = std::make_shared<HealthArguments>();
  CLI::App* health =
      app.add_subcommand("health",
                         "Ask a seek server (seek-planner, seek-aggregator) whether it is serving "
                         "(exit 0 if so, 1 if not).");
  add_remote_options(health, args->remote);
  health->get_option("--server")->required();
  health->add_option(
      "--service", args->service,
      "One service to ask about (seek.v1.Planner, seek.v1.Aggregator); the whole server if "
      "not given");
  health->callback([&run, args] { run = [args] { run_health(*args); }; });
}

}  // namespace seek::cli
