#pragma once
// Prometheus metrics of the gRPC calls a server handles, named as the go-grpc-prometheus
// conventions that dashboards expect:
//   grpc_server_started_total{grpc_service, grpc_method}
//   grpc_server_handled_total{grpc_service, grpc_method, grpc_code}
//   grpc_server_handling_seconds{grpc_service, grpc_method} (histogram)

#include <grpcpp/support/status.h>
#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <memory>
#include <string>

namespace seek::rpc {

class CallMetrics {
 public:
  explicit CallMetrics(std::string service);

  void record_start(const std::string& method);
  void record(const std::string& method, grpc::StatusCode code, double seconds);
  // Calls of `method` started so far (finished or in flight).
  double started(const std::string& method) const;
  std::shared_ptr<prometheus::Registry> registry() const { return registry_; }

 private:
  std::string service_;
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>& started_;
  prometheus::Family<prometheus::Counter>& handled_;
  prometheus::Family<prometheus::Histogram>& handling_seconds_;
};

// "OK", "INVALID_ARGUMENT", ...: the canonical names of gRPC status codes.
const char* status_code_name(grpc::StatusCode code);

}  // namespace seek::rpc
