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

namespace {

bool mentions(const std::string& text, const char* what) {
  return text.find(what) != std::string::npos;
}

// Why an UNAVAILABLE call did not get through, and what to change. gRPC names a refused
// connection and a failed handshake in the status message; a TLS server that drops a plaintext
// client, or an mTLS server that drops a client without an accepted certificate, only closes
// the socket, so the client's own TLS options tell those cases apart.
std::string unreachable(const std::string& message, const RemoteOptions& options) {
  const std::string where = options.service + " at " + options.server;
  if (mentions(message, "certificate verify failed"))
    return where + " answered, but its certificate is not signed by the CA of --tls-ca " +
           options.tls_ca + " (" + message +
           "); pass the CA of its fleet (seek-pki's identity_ca.pem)";
  if (mentions(message, "wrong version number"))
    return where + " answered in plaintext, not TLS (" + message +
           "); leave out --tls-ca, --tls-cert and --tls-key, or start it with --tls-cert/--tls-key";
  if (mentions(message, "Socket closed") || mentions(message, "Connection reset")) {
    if (options.tls_ca.empty())
      return where + " closed a plaintext connection (" + message +
             "); it may serve TLS only: pass --tls-ca (and --tls-cert, --tls-key if it asks for "
             "client certificates)";
    if (options.tls_cert.empty())
      return where + " closed the connection after the TLS handshake (" + message +
             "); it may want a client certificate: pass --tls-cert and --tls-key";
    return where + " closed the connection after the TLS handshake (" + message +
           "); it may not accept the certificate of --tls-cert " + options.tls_cert +
           ": is it signed by the CA the server trusts (its --tls-client-ca)?";
  }
  return "cannot reach " + where + " (" + message + "); is it running? Start it with build/bin/" +
         options.service + " --listen " + options.server;
}

}  // namespace

void throw_status(const grpc::Status& status, const RemoteOptions& options,
                  const std::string& method) {
  const std::string message = status.error_message();
  switch (status.error_code()) {
    case grpc::StatusCode::INVALID_ARGUMENT:
      throw InputError("", message);
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      throw LimitError("", message);
    case grpc::StatusCode::UNAVAILABLE:
      throw RemoteError(unreachable(message, options));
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
