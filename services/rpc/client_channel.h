#pragma once
// The client end of seek's RPC shell: one way to open a channel to a seek service, in plaintext,
// TLS (trusting a CA) or mTLS (also presenting a client certificate). seekctl and seek-agent
// both open their channels here, so they speak to a secured planner the same way.

#include <grpcpp/channel.h>
#include <grpcpp/client_context.h>

#include <memory>
#include <string>

namespace seek::rpc {

// PEM files. An empty `ca` is plaintext; `cert` and `key` go together (mTLS) and need `ca`.
struct ClientTls {
  std::string ca;
  std::string cert;
  std::string key;

  bool enabled() const { return !ca.empty(); }
};

// Throws InputError naming the option or the file when the TLS settings are incomplete or a
// file cannot be read. The channel itself connects lazily, at the first call.
std::shared_ptr<grpc::Channel> open_client_channel(const std::string& address,
                                                   const ClientTls& tls);

// Sets a deadline `seconds` from now.
void set_deadline(grpc::ClientContext& context, double seconds);

}  // namespace seek::rpc
