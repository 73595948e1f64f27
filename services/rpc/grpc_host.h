#pragma once
// The process around a seek gRPC service: the listener (plaintext, TLS or mTLS), gRPC health
// checking and reflection, and Prometheus metrics on a separate port. seek-planner and
// seek-aggregator run their services in one of these; tests run the same object.

#include <grpcpp/server.h>
#include <prometheus/exposer.h>
#include <prometheus/registry.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "services/rpc/access_list.h"

namespace seek::rpc {

struct HostOptions {
  std::string listen = "127.0.0.1:50051";  // port 0: any free port (see port())
  int threads = 0;                         // most concurrent handler threads; 0 = gRPC's default
  int max_message_bytes = 64 << 20;        // request and reply size limit
  // gRPC 1.51 cannot cap connections; what each may hold is bounded instead: a connection that
  // has not finished its TLS handshake and sent its HTTP/2 settings within the handshake
  // timeout is closed, and one connection carries at most max_concurrent_streams calls.
  int handshake_timeout_ms = 10000;
  int max_concurrent_streams = 100;
  std::string tls_certificate_pem;  // with the key: TLS instead of plaintext
  std::string tls_private_key_pem;
  std::string tls_client_ca_pem;  // if set: clients must present a certificate it signed
  // Who may call what (needs tls_client_ca_pem: identities are client certificates); null: all.
  std::shared_ptr<const AccessList> access_list;
  std::string metrics_listen;  // host:port of the Prometheus endpoint; empty: none
};

class GrpcHost {
 public:
  // Starts serving `services`, healthy under `health_name` and ""; `program` names the
  // process in errors. Throws std::runtime_error if an address cannot be bound.
  GrpcHost(const HostOptions& options, const std::vector<grpc::Service*>& services,
           const std::string& health_name, std::shared_ptr<prometheus::Registry> metrics,
           const std::string& program);
  ~GrpcHost();

  int port() const { return port_; }
  const std::string& address() const { return address_; }
  const std::string& metrics_address() const { return metrics_address_; }  // or empty

  void set_serving(bool serving);
  // Health goes NOT_SERVING, new calls are refused, calls in flight get up to `grace` to
  // finish; then the server stops.
  void shutdown(std::chrono::milliseconds grace);
  void wait();

 private:
  std::string health_name_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  int port_ = 0;
  std::string address_;
  std::string metrics_address_;
};

}  // namespace seek::rpc
