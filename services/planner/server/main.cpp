// seek-planner: the stateless gRPC planning service.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "services/planner/server/planner_server.h"

namespace {

std::string read_pem(const std::string& path, const char* what) {
  if (path.empty()) return {};
  std::ifstream in(path);
  if (!in) throw std::runtime_error(std::string("cannot read the ") + what + " " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"seek-planner: the stateless gRPC planning service of seek (fit, plan, score).\n"
               "Health checking (grpc.health.v1) and server reflection are on; metrics are Prometheus text.",
               "seek-planner"};
  seek::server::ServerOptions options;
  std::string tls_cert, tls_key, tls_client_ca, log_level = "info";
  double grace_seconds = 10;
  int max_message_mb = 64;
  options.metrics_listen = "127.0.0.1:9464";
  app.add_option("--listen", options.listen, "HOST:PORT to serve on; loopback unless asked (port 0: any free port)")
      ->envname("SEEK_PLANNER_LISTEN")->capture_default_str();
  app.add_option("--threads", options.threads, "Most RPC handler threads; 0 = gRPC's default")
      ->envname("SEEK_PLANNER_THREADS")->capture_default_str();
  app.add_option("--max-message-mb", max_message_mb, "Largest request or reply, MiB (bigger fits: UploadDemonstrations)")
      ->envname("SEEK_PLANNER_MAX_MESSAGE_MB")->check(CLI::Range(1, 1024))->capture_default_str();
  app.add_option("--tls-cert", tls_cert, "Server certificate (PEM): serve TLS instead of plaintext")
      ->envname("SEEK_PLANNER_TLS_CERT");
  app.add_option("--tls-key", tls_key, "Server private key (PEM)")->envname("SEEK_PLANNER_TLS_KEY");
  app.add_option("--tls-client-ca", tls_client_ca, "CA (PEM) that client certificates must chain to (mTLS)")
      ->envname("SEEK_PLANNER_TLS_CLIENT_CA");
  app.add_option("--metrics", options.metrics_listen, "HOST:PORT of the Prometheus endpoint /metrics, or off")
      ->envname("SEEK_PLANNER_METRICS")->capture_default_str();
  app.add_option("--grace", grace_seconds, "Seconds in-flight calls get to finish after SIGTERM/SIGINT")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (options.metrics_listen == "off") options.metrics_listen.clear();
  if (tls_cert.empty() != tls_key.empty()) {
    std::fprintf(stderr, "seek-planner: error: --tls-cert and --tls-key go together\n");
    return 2;
  }
  options.max_message_bytes = max_message_mb << 20;
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %l %v");

  // Signals go to a watcher thread only: block them everywhere before gRPC starts threads.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::unique_ptr<seek::server::PlannerServer> server;
  try {
    options.tls_certificate_pem = read_pem(tls_cert, "TLS certificate");
    options.tls_private_key_pem = read_pem(tls_key, "TLS key");
    options.tls_client_ca_pem = read_pem(tls_client_ca, "client CA");
    server = std::make_unique<seek::server::PlannerServer>(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seek-planner: error: %s\n", e.what());
    return 1;
  }
  spdlog::info("seek-planner listening on {} ({}{}); health and reflection on; metrics {}", server->address(),
               tls_cert.empty() ? "plaintext" : "TLS", tls_client_ca.empty() ? "" : ", client certificates required",
               options.metrics_listen.empty() ? "off" : "on http://" + server->metrics_address() + "/metrics");

  std::thread watcher([&] {
    int received = 0;
    sigwait(&signals, &received);
    spdlog::info("{}: health NOT_SERVING, finishing calls in flight (up to {} s)", strsignal(received), grace_seconds);
    server->shutdown(std::chrono::milliseconds(static_cast<long>(grace_seconds * 1000)));
  });
  server->wait();
  watcher.join();
  spdlog::info("seek-planner stopped");
  return 0;
}
