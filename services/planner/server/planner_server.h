#pragma once
// The seek-planner server: the Planner service with gRPC health checking and reflection, an
// optional TLS (and mTLS) listener, and Prometheus metrics on a separate port. seek-planner's
// main and the tests run the same object.

#include <grpcpp/server.h>
#include <prometheus/exposer.h>

#include <chrono>
#include <memory>
#include <string>

#include "services/planner/server/call_metrics.h"
#include "services/planner/server/planner_service.h"

namespace seek::server {

struct ServerOptions {
  std::string listen = "127.0.0.1:50051";  // port 0: any free port (see port())
  int threads = 0;                          // most concurrent handler threads; 0 = gRPC's default
  int max_message_bytes = 64 << 20;         // request and reply size limit
  std::string tls_certificate_pem;          // with the key: TLS instead of plaintext
  std::string tls_private_key_pem;
  std::string tls_client_ca_pem;            // if set: clients must present a certificate it signed
  std::string metrics_listen;               // host:port of the Prometheus endpoint; empty: none
  ServiceLimits limits;
};

class PlannerServer {
 public:
  // Starts serving; throws std::runtime_error if the address cannot be bound.
  explicit PlannerServer(const ServerOptions& options);
  ~PlannerServer();

  int port() const { return port_; }
  const std::string& address() const { return address_; }
  // host:port of /metrics, or empty.
  const std::string& metrics_address() const { return metrics_address_; }

  // Health goes NOT_SERVING, new calls are refused, calls in flight get up to `grace` to
  // finish; then the server stops.
  void shutdown(std::chrono::milliseconds grace);
  void wait();

 private:
  CallMetrics metrics_;
  PlannerService service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  int port_ = 0;
  std::string address_;
  std::string metrics_address_;
};

// The name of the service in health checks.
inline constexpr const char* kPlannerServiceName = "seek.v1.Planner";

}  // namespace seek::server
