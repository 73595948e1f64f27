#include "clients/seekctl/remote.h"

#include "services/base/error.h"
#include "services/rpc/client_channel.h"

namespace seek::cli {

void add_remote_options(CLI::App* command, RemoteOptions& options, const std::string& server_help,
                        const std::string& server_env) {
  const std::string group = "Remote";
  command->add_option("--server", options.server, server_help)->envname(server_env)->group(group);
  command->add_option("--timeout", options.timeout, "Deadline of each call to the server, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(group);
  command->add_option("--tls-ca", options.tls_ca, "Talk TLS, trusting this CA certificate (PEM)")
      ->group(group);
  command->add_option("--tls-cert", options.tls_cert, "Client certificate (PEM) for mTLS")
      ->group(group);
  command->add_option("--tls-key", options.tls_key, "Client private key (PEM) for mTLS")
      ->group(group);
}

std::shared_ptr<grpc::Channel> open_channel(const RemoteOptions& options) {
  return rpc::open_client_channel(options.server,
                                  {options.tls_ca, options.tls_cert, options.tls_key});
}

void set_deadline(grpc::ClientContext& context, const RemoteOptions& options) {
  rpc::set_deadline(context, options.timeout);
}

void throw_status(const grpc::Status& status, const RemoteOptions& options,
                  const std::string& method) {
  const std::string message = status.error_message();
  switch (status.error_code()) {
    case grpc::StatusCode::INVALID_ARGUMENT:
      throw InputError("", message);
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      throw LimitError("", message);
    case grpc::StatusCode::UNAVAILABLE:
      throw RemoteError("cannot reach " + options.service + " at " + options.server + " (" +
                        message + "); is it running? Start it with build/bin/" + options.service +
                        " --listen " + options.server);
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      throw RemoteError(method + " did not finish within " + std::to_string(options.timeout) +
                        " s; raise --timeout or ask for less work");
    case grpc::StatusCode::UNAUTHENTICATED:
      throw RemoteError(options.service + " refused the client's credentials (" + message +
                        "); check --tls-*");
    default:
      throw RemoteError(method + " failed: " + message);
  }
}

}  // namespace seek::cli
