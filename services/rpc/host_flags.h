#pragma once
// The command line every seek service shares: --listen, --threads, --max-message-mb, TLS and
// the --access-list of client identities,
// --metrics, --grace and --log-level (each also from SEEK_<SERVICE>_<FLAG>), and a graceful
// stop on SIGINT or SIGTERM.

#include <signal.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "services/base/error.h"
#include "services/rpc/grpc_host.h"

namespace seek::rpc {

struct HostFlags {
  std::string tls_cert, tls_key, tls_client_ca;  // PEM files
  std::string access_list;                       // file (access_list.h); empty: none
  double grace_seconds = 10;
  int max_message_mb = 64;
  std::string log_level = "info";
};

// `env_prefix` as "SEEK_PLANNER"; `default_listen` and `default_metrics` as "127.0.0.1:50051".
void add_host_flags(CLI::App& app, HostOptions& options, HostFlags& flags,
                    const std::string& env_prefix, const std::string& default_listen,
                    const std::string& default_metrics);

// Reads the PEM files and settles --metrics off and the message limit; logging as the flags
// say. Throws InputError naming the flag.
void apply_host_flags(HostOptions& options, const HostFlags& flags);

// Blocks SIGINT and SIGTERM in this thread and every thread it starts later: call it before
// gRPC (or anything) starts threads. wait_for_termination then takes them.
sigset_t block_termination_signals();

// Waits for SIGINT or SIGTERM; logs it; calls `stop` with the grace period.
void wait_for_termination(const sigset_t& signals, double grace_seconds,
                          const std::function<void()>& stop);

// The rest of a service's main once its flags are parsed: block the termination signals,
// apply the host flags, start the server (InputError: exit 2; any other failure: exit 1),
// announce it, serve until SIGINT or SIGTERM, stop within the grace period. Returns the exit
// code. Server has shutdown(milliseconds) and wait().
template <class Server>
int serve(const char* program, HostOptions& options, const HostFlags& flags,
          const std::function<std::unique_ptr<Server>()>& start,
          const std::function<void(Server&)>& announce) {
  const sigset_t signals = block_termination_signals();
  std::unique_ptr<Server> server;
  try {
    apply_host_flags(options, flags);
    server = start();
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 1;
  }
  announce(*server);
  std::thread watcher([&] {
    wait_for_termination(signals, flags.grace_seconds, [&] {
      server->shutdown(std::chrono::milliseconds(static_cast<long>(flags.grace_seconds * 1000)));
    });
  });
  server->wait();
  watcher.join();
  server.reset();
  spdlog::info("{} stopped", program);
  return 0;
}

}  // namespace seek::rpc
