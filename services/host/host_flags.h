#pragma once
// The command line every seek service shares: --listen, --threads, --max-message-mb, TLS,
// --metrics, --grace and --log-level (each also from SEEK_<SERVICE>_<FLAG>), and a graceful
// stop on SIGINT or SIGTERM.

#include <signal.h>

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "services/host/grpc_host.h"

namespace seek::host {

struct HostFlags {
  std::string tls_cert, tls_key, tls_client_ca;  // PEM files
  double grace_seconds = 10;
  int max_message_mb = 64;
  std::string log_level = "info";
};

// `env_prefix` as "SEEK_PLANNER"; `default_listen` and `default_metrics` as "127.0.0.1:50051".
void add_host_flags(CLI::App& app, HostOptions& options, HostFlags& flags, const std::string& env_prefix,
                    const std::string& default_listen, const std::string& default_metrics);

// Reads the PEM files and settles --metrics off and the message limit; logging as the flags
// say. Throws InputError naming the flag.
void apply_host_flags(HostOptions& options, const HostFlags& flags);

// Blocks SIGINT and SIGTERM in this thread and every thread it starts later: call it before
// gRPC (or anything) starts threads. wait_for_termination then takes them.
sigset_t block_termination_signals();

// Waits for SIGINT or SIGTERM; logs it; calls `stop` with the grace period.
void wait_for_termination(const sigset_t& signals, double grace_seconds, const std::function<void()>& stop);

}  // namespace seek::host
