#pragma once
// The seek-planner server: the Planner service in a GrpcHost (health, reflection, TLS,
// metrics). seek-planner's main and the tests run the same object.

#include <chrono>
#include <memory>
#include <string>

#include "services/planner/server/planner_service.h"
#include "services/rpc/call_metrics.h"
#include "services/rpc/grpc_host.h"

namespace seek::server {

struct ServerOptions : rpc::HostOptions {
  ServiceLimits limits;
};

// The name of the service in health checks.
inline constexpr const char* kPlannerServiceName = "seek.v1.Planner";

class PlannerServer {
 public:
  // Starts serving; throws std::runtime_error if the address cannot be bound.
  explicit PlannerServer(const ServerOptions& options);

  int port() const { return host_->port(); }
  const std::string& address() const { return host_->address(); }
  const std::string& metrics_address() const { return host_->metrics_address(); }
  void shutdown(std::chrono::milliseconds grace) { host_->shutdown(grace); }
  void wait() { host_->wait(); }
  const rpc::CallMetrics& metrics() const { return metrics_; }

 private:
  rpc::CallMetrics metrics_;
  PlannerService service_;
  std::unique_ptr<rpc::GrpcHost> host_;
};

}  // namespace seek::server
