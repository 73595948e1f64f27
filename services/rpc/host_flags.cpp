#include "services/rpc/host_flags.h"

#include <spdlog/spdlog.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "services/base/error.h"

namespace seek::rpc {
namespace {

std::string read_pem(const std::string& path, const std::string& flag) {
  if (path.empty()) return {};
  std::ifstream in(path);
  if (!in) throw InputError(flag, "cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

void add_host_flags(CLI::App& app, HostOptions& options, HostFlags& flags,
                    const std::string& env_prefix, const std::string& default_listen,
                    const std::string& default_metrics) {
  options.listen = default_listen;
  options.metrics_listen = default_metrics;
  app.add_option("--listen", options.listen,
                 "HOST:PORT to serve on; loopback unless asked (port 0: any free port)")
      ->envname(env_prefix + "_LISTEN")
      ->capture_default_str();
  app.add_option("--threads", options.threads, "Most RPC handler threads; 0 = gRPC's default")
      ->envname(env_prefix + "_THREADS")
      ->capture_default_str();
  app.add_option("--max-message-mb", flags.max_message_mb, "Largest request or reply, MiB")
      ->envname(env_prefix + "_MAX_MESSAGE_MB")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--tls-cert", flags.tls_cert,
                 "Server certificate (PEM): serve TLS instead of plaintext")
      ->envname(env_prefix + "_TLS_CERT");
  app.add_option("--tls-key", flags.tls_key, "Server private key (PEM)")
      ->envname(env_prefix + "_TLS_KEY");
  app.add_option("--tls-client-ca", flags.tls_client_ca,
                 "CA (PEM) that client certificates must chain to (mTLS)")
      ->envname(env_prefix + "_TLS_CLIENT_CA");
  app.add_option("--access-list", flags.access_list,
                 "File of which client certificates (by CN) may make planning, statistics or "
                 "admin calls; needs --tls-client-ca (format: services/rpc/access_list.h)")
      ->envname(env_prefix + "_ACCESS_LIST");
  app.add_option("--metrics", options.metrics_listen,
                 "HOST:PORT of the Prometheus endpoint /metrics, or off")
      ->envname(env_prefix + "_METRICS")
      ->capture_default_str();
  app.add_option("--grace", flags.grace_seconds,
                 "Seconds in-flight calls get to finish after SIGTERM/SIGINT")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--log-level", flags.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
}

void apply_host_flags(HostOptions& options, const HostFlags& flags) {
  if (options.metrics_listen == "off") options.metrics_listen.clear();
  if (flags.tls_cert.empty() != flags.tls_key.empty())
    throw InputError("--tls-cert", "and --tls-key go together");
  options.max_message_bytes = flags.max_message_mb << 20;
  options.tls_certificate_pem = read_pem(flags.tls_cert, "--tls-cert");
  options.tls_private_key_pem = read_pem(flags.tls_key, "--tls-key");
  options.tls_client_ca_pem = read_pem(flags.tls_client_ca, "--tls-client-ca");
  if (!flags.access_list.empty()) {
    if (options.tls_client_ca_pem.empty()) {
      throw InputError("--access-list",
                       "needs --tls-client-ca: the identities it names are client certificates");
    }
    options.access_list = std::make_shared<AccessList>(AccessList::load(flags.access_list));
  }
  spdlog::set_level(spdlog::level::from_str(flags.log_level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %l %v");
}

sigset_t block_termination_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

void wait_for_termination(const sigset_t& signals, double grace_seconds,
                          const std::function<void()>& stop) {
  int received = 0;
  sigwait(&signals, &received);
  spdlog::info("{}: health NOT_SERVING, finishing calls in flight (up to {} s)",
               strsignal(received), grace_seconds);
  stop();
}

}  // namespace seek::rpc
