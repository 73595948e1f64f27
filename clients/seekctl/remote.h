#pragma once
// seekctl as a client of seek's services (seek-planner, seek-aggregator): channels, deadlines,
// and status codes as exit codes.

#include <grpcpp/channel.h>
#include <grpcpp/client_context.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <stdexcept>
#include <string>

namespace seek::cli {

struct RemoteOptions {
  std::string service = "seek-planner";  // for messages: what runs at `server`
  std::string server;                    // host:port; empty: run in-process (where the command can)
  double timeout = 60;                   // s, the deadline of every call
  std::string tls_ca;                    // PEM file: use TLS, trusting this CA
  std::string tls_cert;                  // PEM files: present a client certificate (mTLS)
  std::string tls_key;
  std::string dashboard;  // host:port of seek-aggregator --http, read instead

  bool remote() const { return !server.empty() || !dashboard.empty(); }
};

// A failure of the call itself (unreachable server, deadline, internal error): exit code 1.
class RemoteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// --server (from the environment variable `server_env` too), --timeout and the TLS options.
void add_remote_options(CLI::App* command, RemoteOptions& options,
                        const std::string& server_help =
                            "Ask seek-planner at HOST:PORT instead of computing in-process",
                        const std::string& server_env = "SEEK_SERVER");
std::shared_ptr<grpc::Channel> open_channel(const RemoteOptions& options);
void set_deadline(grpc::ClientContext& context, const RemoteOptions& options);

// INVALID_ARGUMENT and RESOURCE_EXHAUSTED become InputError (exit code 2), everything else a
// RemoteError that says what to do next.
[[noreturn]] void throw_status(const grpc::Status& status, const RemoteOptions& options,
                               const std::string& method);

// One unary call of `Service` at options.server, within options' deadline; a failed status is
// thrown as throw_status says. Example:
//   call<v1::Planner>(remote, &v1::Planner::Stub::PlanSearch, request, "PlanSearch")
template <class Service, class Request, class Reply>
Reply call(const RemoteOptions& options,
           grpc::Status (Service::Stub::*method)(grpc::ClientContext*, const Request&, Reply*),
           const Request& request, const char* method_name) {
  const auto stub = Service::NewStub(open_channel(options));
  grpc::ClientContext context;
  set_deadline(context, options);
  Reply reply;
  const grpc::Status status = ((*stub).*method)(&context, request, &reply);
  if (!status.ok()) throw_status(status, options, method_name);
  return reply;
}

}  // namespace seek::cli
