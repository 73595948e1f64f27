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
  std::string service = "seek.v1.Planner";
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
    throw RemoteError(args.service + " is " + name + " at " + args.remote.server);
  }
}

}  // namespace

void add_health_command(CLI::App& app, Action& run) {
  auto args = std::make_shared<HealthArguments>();
  CLI::App* health =
      app.add_subcommand("health",
                         "Ask seek-planner (or seek-aggregator, --service seek.v1.Aggregator) "
                         "whether it is serving (exit 0 if so, 1 if not).");
  add_remote_options(health, args->remote);
  health->get_option("--server")->required();
  health
      ->add_option(
          "--service", args->service,
          "Service to ask about: seek.v1.Planner, seek.v1.Aggregator; empty for the whole server")
      ->capture_default_str();
  health->callback([&run, args] { run = [args] { run_health(*args); }; });
}

}  // namespace seek::cli
