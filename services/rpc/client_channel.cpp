#include "services/rpc/client_channel.h"

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>

#include <chrono>

#include "services/base/error.h"
#include "services/base/files.h"

namespace seek::rpc {
namespace {

// A name that resolves to several replicas (a headless Service, a DNS round robin) is balanced
// over all of them, not pinned to the first. The planner's calls are pure functions of their
// request, so gRPC may retry one that found a replica unreachable on another of the name's
// addresses (before any reply, as gRPC retries).
constexpr const char* kServiceConfig = R"({
  "loadBalancingConfig": [{"round_robin": {}}],
  "methodConfig": [{
    "name": [{"service": "seek.v1.Planner"}],
    "retryPolicy": {
      "maxAttempts": 3,
      "initialBackoff": "0.05s",
      "maxBackoff": "0.5s",
      "backoffMultiplier": 2,
      "retryableStatusCodes": ["UNAVAILABLE"]
    }
  }]
})";

}  // namespace

std::shared_ptr<grpc::Channel> open_client_channel(const std::string& address,
                                                   const ClientTls& tls) {
  if (tls.cert.empty() != tls.key.empty()) {
    throw InputError(tls.cert.empty() ? "tls-cert" : "tls-key",
                     "a client certificate and its key go together (mTLS): give both, or neither");
  }
  if (!tls.cert.empty() && tls.ca.empty()) {
    throw InputError("tls-ca", "mTLS needs the CA that signed the server's certificate as well");
  }
  grpc::ChannelArguments arguments;
  // Plans of 10^5 waypoints and statistics of 10^5 records exceed gRPC's 4 MiB default.
  arguments.SetMaxReceiveMessageSize(256 << 20);
  arguments.SetMaxSendMessageSize(256 << 20);
  arguments.SetServiceConfigJSON(kServiceConfig);
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (tls.enabled()) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = read_text_file(tls.ca);
    if (!tls.cert.empty()) {
      ssl.pem_cert_chain = read_text_file(tls.cert);
      ssl.pem_private_key = read_text_file(tls.key);
    }
    credentials = grpc::SslCredentials(ssl);
  }
  return grpc::CreateCustomChannel(address, credentials, arguments);
}

void set_deadline(grpc::ClientContext& context, double seconds) {
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::microseconds(static_cast<long>(seconds * 1e6)));
}

}  // namespace seek::rpc
