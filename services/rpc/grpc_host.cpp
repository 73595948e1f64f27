#include "services/rpc/grpc_host.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/resource_quota.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>

#include <stdexcept>

namespace seek::rpc {
namespace {

constexpr int kMaxConnectionAgeMs = 5 * 60 * 1000;
constexpr int kMaxConnectionAgeGraceMs = 60 * 1000;

}  // namespace

GrpcHost::GrpcHost(const HostOptions& options, const std::vector<grpc::Service*>& services,
                   const std::string& health_name, std::shared_ptr<prometheus::Registry> metrics,
                   const std::string& program)
    : health_name_(health_name) {
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  if (options.access_list && options.tls_client_ca_pem.empty()) {
    throw std::invalid_argument(
        "an access list needs client certificates (--tls-client-ca): identities come from them");
  }
  std::shared_ptr<grpc::ServerCredentials> credentials = grpc::InsecureServerCredentials();
  if (!options.tls_certificate_pem.empty()) {
    grpc::SslServerCredentialsOptions ssl(
        options.tls_client_ca_pem.empty()
            ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
            : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
    ssl.pem_root_certs = options.tls_client_ca_pem;
    ssl.pem_key_cert_pairs.push_back({options.tls_private_key_pem, options.tls_certificate_pem});
    credentials = grpc::SslServerCredentials(ssl);
  }

  grpc::ServerBuilder builder;
  // gRPC shares ports (SO_REUSEPORT) by default: two servers would split one port's calls.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  // Connections are closed after a while (calls in flight get the grace to finish), so clients
  // balancing over a name's addresses resolve it again and find replicas added since.
  builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS, kMaxConnectionAgeMs);
  builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS, kMaxConnectionAgeGraceMs);
  builder.AddChannelArgument(GRPC_ARG_SERVER_HANDSHAKE_TIMEOUT_MS, options.handshake_timeout_ms);
  builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, options.max_concurrent_streams);
  builder.AddListeningPort(options.listen, credentials, &port_);
  for (grpc::Service* service : services) builder.RegisterService(service);
  builder.SetMaxReceiveMessageSize(options.max_message_bytes);
  builder.SetMaxSendMessageSize(options.max_message_bytes);
  if (options.threads > 0) {
    grpc::ResourceQuota quota(program);
    quota.SetMaxThreads(options.threads + 2);  // handlers plus gRPC's pollers
    builder.SetResourceQuota(quota);
  }
  server_ = builder.BuildAndStart();
  if (!server_ || port_ == 0) {
    throw std::runtime_error(
        "cannot listen on " + options.listen +
        " (in use, or not an address of this machine); choose another with --listen");
  }
  address_ = options.listen.substr(0, options.listen.rfind(':')) + ":" + std::to_string(port_);
  set_serving(true);

  if (!options.metrics_listen.empty()) {
    try {
      exposer_ = std::make_unique<prometheus::Exposer>(options.metrics_listen);
    } catch (const std::exception& e) {
      server_->Shutdown();
      throw std::runtime_error(
          "cannot serve metrics on " + options.metrics_listen + " (" + e.what() +
          "); choose another with --metrics or turn them off with --metrics off");
    }
    exposer_->RegisterCollectable(metrics);
    const std::vector<int> ports = exposer_->GetListeningPorts();
    metrics_address_ = options.metrics_listen.substr(0, options.metrics_listen.rfind(':')) + ":" +
                       std::to_string(ports.empty() ? 0 : ports.front());
  }
}

GrpcHost::~GrpcHost() {
  if (server_) {
    server_->Shutdown(std::chrono::system_clock::now());
    server_->Wait();
  }
}

void GrpcHost::set_serving(bool serving) {
  server_->GetHealthCheckService()->SetServingStatus(health_name_, serving);
  server_->GetHealthCheckService()->SetServingStatus("", serving);
}

void GrpcHost::shutdown(std::chrono::milliseconds grace) {
  set_serving(false);
  server_->Shutdown(std::chrono::system_clock::now() + grace);
}

void GrpcHost::wait() { server_->Wait(); }

}  // namespace seek::rpc
