#include "services/aggregator/dashboard.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <openssl/pem.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "services/aggregator/dashboard_assets.h"
#include "services/aggregator/dashboard_query.h"
#include "services/base/error.h"
#include "services/plot/figures.h"
#include "services/records/outcome_classes.h"
#include "services/records/statistics.h"
#include "services/records/trace_csv.h"

// Last: it includes <resolv.h>, whose _res macro breaks Eigen's headers included after it.
#include <httplib.h>  // NOLINT(llvm-include-order)

namespace seek::aggregate {
namespace {

struct Reply {
  int status = 200;
  std::string type = "application/json";
  std::string body;
};

void send(httplib::Response& response, const Reply& reply) {
  // The page fetches only from its own origin; nothing is cached, every poll is fresh.
  response.status = reply.status;
  response.set_header("Cache-Control", "no-store");
  response.set_header("X-Content-Type-Options", "nosniff");
  response.set_header("Content-Security-Policy", "default-src 'self'; img-src 'self' data:");
  response.set_content(reply.body, reply.type.c_str());
}

std::string content_type(const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (extension == ".html") return "text/html; charset=utf-8";
  if (extension == ".css") return "text/css; charset=utf-8";
  return "text/javascript; charset=utf-8";
}

std::string json_of(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string out;
  if (!google::protobuf::util::MessageToJsonString(message, &out, options).ok())
    throw InternalError("a reply could not be written as JSON");
  return out;
}

Reply error(int status, const std::string& message) {
  google::protobuf::Struct body;
  (*body.mutable_fields())["error"].set_string_value(message);
  return {status, "application/json", json_of(body)};
}

// A query parameter's value, or nullopt when the query lacks it.
std::optional<std::string> parameter(const httplib::Request& request, const std::string& name) {
  if (!request.has_param(name.c_str())) return std::nullopt;
  std::string value = request.get_param_value(name.c_str());
  if (value.size() > 4096) throw InputError(name, "is over 4096 characters");
  return value;
}

template <class T, void (*Free)(T*)>
struct OpenSslFree {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, OpenSslFree<BIO, BIO_free_all>>;
using Certificate = std::unique_ptr<X509, OpenSslFree<X509, X509_free>>;

Bio memory_bio(const std::string& pem) {
  return Bio(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())));
}

// The server's certificate chain and key, and the CA whose clients it admits, from PEM.
bool configure_tls(SSL_CTX& context, const DashboardTls& tls) {
  Bio chain = memory_bio(tls.certificate_pem);
  Certificate leaf(PEM_read_bio_X509(chain.get(), nullptr, nullptr, nullptr));
  if (!leaf || SSL_CTX_use_certificate(&context, leaf.get()) != 1) return false;
  while (X509* extra = PEM_read_bio_X509(chain.get(), nullptr, nullptr, nullptr))
    SSL_CTX_add_extra_chain_cert(&context, extra);  // the context owns it now
  Bio key_bio = memory_bio(tls.private_key_pem);
  EVP_PKEY* key = PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr);
  const bool key_ok = key && SSL_CTX_use_PrivateKey(&context, key) == 1;
  EVP_PKEY_free(key);
  if (!key_ok || SSL_CTX_check_private_key(&context) != 1) return false;
  SSL_CTX_set_min_proto_version(&context, TLS1_2_VERSION);
  if (tls.client_ca_pem.empty()) return true;
  X509_STORE* store = SSL_CTX_get_cert_store(&context);
  Bio ca = memory_bio(tls.client_ca_pem);
  int authorities = 0;
  while (Certificate c{PEM_read_bio_X509(ca.get(), nullptr, nullptr, nullptr)}) {
    if (X509_STORE_add_cert(store, c.get()) != 1) return false;
    ++authorities;
  }
  SSL_CTX_set_verify(&context, SSL_VERIFY_PEER | SSL_VERIFY_FAIL_IF_NO_PEER_CERT, nullptr);
  return authorities > 0;
}

// The common name of the client's certificate, or "" (plaintext, or TLS without one).
std::string client_identity(const httplib::Request& request) {
  if (request.ssl == nullptr) return "";
  const Certificate peer(SSL_get1_peer_certificate(request.ssl));
  if (!peer) return "";
  char name[256] = "";
  if (X509_NAME_get_text_by_NID(X509_get_subject_name(peer.get()), NID_commonName, name,
                                sizeof name) < 0)
    return "";
  return name;
}

}  // namespace

struct Dashboard::Handlers {
  using Serve = Reply (Handlers::*)(const httplib::Request&) const;

  // A route's reply, or the error its exception stands for.
  Reply answer(Serve serve, const httplib::Request& request) const {
    try {
      return (this->*serve)(request);
    } catch (const InputError& e) {
      return error(400, e.what());
    } catch (const std::runtime_error& e) {
      return error(503,
                   std::string("the trial store cannot be read now (") + e.what() + "); retry");
    } catch (const std::exception& e) {
      spdlog::error("dashboard: {}", e.what());
      return error(500, e.what());
    }
  }

  // With client certificates: the access list's `statistics` class may read.
  std::optional<Reply> refusal(const httplib::Request& request) const {
    if (!options.access_list) return std::nullopt;
    const grpc::Status status = options.access_list->check(
        client_identity(request), rpc::CallClass::kStatistics, request.path.c_str());
    if (status.ok()) return std::nullopt;
    return error(status.error_code() == grpc::StatusCode::UNAUTHENTICATED ? 401 : 403,
                 status.error_message());
  }

  Handlers(const DashboardOptions& o, const TrialStore& s, RobotsSource r)
      : options(o), store(s), robots(std::move(r)) {}

  Reply page(const httplib::Request& request) const {
    const std::string& uri = request.path;
    for (const Asset& asset : dashboard_assets()) {
      if (uri == asset.path || (uri == "/" && asset.path == std::string("/index.html")))
        return {200, content_type(asset.path), std::string(asset.content)};
    }
    return error(404, "no page " + uri + "; the dashboard is at /");
  }

  Reply about(const httplib::Request&) const {
    google::protobuf::Struct body;
    (*body.mutable_fields())["store"].set_string_value(store.name());
    (*body.mutable_fields())["version"].set_string_value(SEEK_VERSION);
    (*body.mutable_fields())["traces"].set_bool_value(!options.traces.empty());
    google::protobuf::Struct& classes =
        *(*body.mutable_fields())["outcome_classes"].mutable_struct_value();
    for (const auto& [outcome, c] : records::outcome_classes())
      (*classes.mutable_fields())[outcome].set_string_value(records::to_string(c));
    return {200, "application/json", json_of(body)};
  }

  Reply robots_json(const httplib::Request&) const {
    v1::ListRobotsReply reply;
    for (auto& r : robots()) *reply.add_robots() = std::move(r);
    return {200, "application/json", json_of(reply)};
  }

  Reply stats_json(const httplib::Request& http) const {
    const v1::StatsRequest request =
        stats_request_from_query([&](const std::string& name) { return parameter(http, name); });
    return {200, "application/json", json_of(store.stats(request))};
  }

  Reply trials_json(const httplib::Request& http) const {
    const v1::ListTrialsRequest request =
        trials_request_from_query([&](const std::string& name) { return parameter(http, name); });
    v1::ListTrialsReply reply;
    for (auto& r : store.select(request.filter(), request.limit()))
      *reply.add_trials() = std::move(r);
    return {200, "application/json", json_of(reply)};
  }

  Reply trace(const httplib::Request& request) const {
    const std::optional<std::string> trial = parameter(request, "trial");
    if (!trial || trial->empty()) throw InputError("trial", "is missing: name the trial id");
    if (options.traces.empty()) {
      return error(404,
                   "this seek-aggregator has no trace folder; start it with --traces DIR "
                   "where the agents write theirs (seek-agent --trace)");
    }
    const std::filesystem::path file =
        std::filesystem::path(options.traces) / records::trial_file_name("trace", *trial);
    std::ifstream in(file);
    if (!in) return error(404, "no trace of trial " + *trial + " (" + file.string() + ")");
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    return {200, "image/svg+xml",
            plot::trace_figure(records::parse_trace_csv(text, file.string()))};
  }

  // The fleet's news, for /api/events: the robots and the newest stored trial, read once a
  // second by one thread however many pages are open. A new sequence number each time they
  // change.
  void publish_news() {
    std::unique_lock lock(news_mutex);
    while (!stopping) {
      lock.unlock();
      std::string news = read_news();
      lock.lock();
      if (news != latest_news) {
        latest_news = std::move(news);
        ++news_sequence;
        news_changed.notify_all();
      }
      news_changed.wait_for(lock, kNewsPeriod, [&] { return stopping; });
    }
  }

  std::string read_news() const {
    v1::ListRobotsReply fleet;
    for (auto& r : robots()) *fleet.add_robots() = std::move(r);
    google::protobuf::Struct newest;
    try {
      const auto trials = store.select(v1::TrialFilter(), 1);
      (*newest.mutable_fields())["trial_id"].set_string_value(
          trials.empty() ? "" : trials.front().trial_id());
    } catch (const std::exception& e) {  // on this thread, uncaught would end the aggregator
      (*newest.mutable_fields())["error"].set_string_value(e.what());
    }
    return "{\"robots\":" + json_of(fleet) + ",\"newest\":" + json_of(newest) + "}";
  }

  // One page's stream: each news once (the latest at once), and a comment line when there has
  // been none for kHeartbeat, so that a page gone away is noticed by the failed write.
  bool stream_news(std::uint64_t& seen, httplib::DataSink& sink) {
    std::string message;
    {
      std::unique_lock lock(news_mutex);
      news_changed.wait_for(lock, kHeartbeat, [&] { return stopping || news_sequence != seen; });
      if (stopping) {
        lock.unlock();  // a slow page's last write must not hold the others up
        sink.done();    // the stream's last chunk: the page sees it end, not break
        return true;
      }
      if (news_sequence != seen) {
        seen = news_sequence;
        message = "id: " + std::to_string(seen) + "\nevent: fleet\ndata: " + latest_news + "\n\n";
      } else {
        message = ": no news\n\n";
      }
    }
    return sink.write(message.data(), message.size());
  }

  void stop_news() {
    {
      std::lock_guard lock(news_mutex);
      stopping = true;
    }
    news_changed.notify_all();
    if (news_thread.joinable()) news_thread.join();
  }

  static constexpr std::chrono::seconds kNewsPeriod{1};
  static constexpr std::chrono::seconds kHeartbeat{15};

  DashboardOptions options;
  const TrialStore& store;
  RobotsSource robots;
  std::mutex news_mutex;
  std::condition_variable news_changed;
  std::string latest_news;
  std::uint64_t news_sequence = 0;
  bool stopping = false;
  std::thread news_thread;
};

Dashboard::Dashboard(const DashboardOptions& options, const TrialStore& store, RobotsSource robots)
    : handlers_(std::make_unique<Handlers>(options, store, std::move(robots))) {
  // A client that goes away mid-reply must be a failed write, not the aggregator's end: OpenSSL
  // writes with write(2), which raises SIGPIPE (plain sockets are sent with MSG_NOSIGNAL).
  std::signal(SIGPIPE, SIG_IGN);
  if (options.tls) {
    const DashboardTls tls = *options.tls;
    auto https = std::make_unique<httplib::SSLServer>(
        [tls](SSL_CTX& context) { return configure_tls(context, tls); });
    if (!https->is_valid()) {
      throw std::runtime_error(
          "cannot serve the dashboard over TLS: its certificate, key or "
          "client CA does not load (check --tls-cert, --tls-key and "
          "--tls-client-ca)");
    }
    server_ = std::move(https);
  } else {
    server_ = std::make_unique<httplib::Server>();
  }
  Handlers* h = handlers_.get();
  server_->set_pre_routing_handler(
      [h](const httplib::Request& request, httplib::Response& response) {
        const std::optional<Reply> refused = h->refusal(request);
        if (!refused) return httplib::Server::HandlerResponse::Unhandled;
        send(response, *refused);
        return httplib::Server::HandlerResponse::Handled;
      });
  const auto route = [&](const std::string& pattern, Handlers::Serve serve) {
    server_->Get(pattern, [h, serve](const httplib::Request& request, httplib::Response& response) {
      send(response, h->answer(serve, request));
    });
  };
  route("/api/about", &Handlers::about);
  route("/api/robots", &Handlers::robots_json);
  route("/api/stats", &Handlers::stats_json);
  route("/api/trials", &Handlers::trials_json);
  route("/trace.svg", &Handlers::trace);
  // Server-sent events: the page is told of news instead of polling for it.
  server_->Get("/api/events", [h](const httplib::Request&, httplib::Response& response) {
    response.set_header("Cache-Control", "no-store");
    response.set_chunked_content_provider(
        "text/event-stream",
        [h, seen = std::uint64_t{0}](std::size_t, httplib::DataSink& sink) mutable {
          return h->stream_news(seen, sink);
        });
  });
  route("/.*", &Handlers::page);  // the page and its assets; 404 for anything else
  // A worker per open page (its event stream) and per request: kWorkers pages at once.
  server_->new_task_queue = [] { return new httplib::ThreadPool(kWorkers); };
  server_->set_read_timeout(10, 0);
  server_->set_write_timeout(10, 0);
  // SO_REUSEADDR (a restart binds through TIME_WAIT) but not cpp-httplib's default
  // SO_REUSEPORT, with which a second aggregator would share the port instead of being told.
  server_->set_socket_options([](socket_t socket) {
    int yes = 1;
    setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });

  const auto colon = options.listen.rfind(':');
  const std::string host = options.listen.substr(0, colon);
  const int wanted = colon == std::string::npos ? 0 : std::atoi(options.listen.c_str() + colon + 1);
  const int port = wanted == 0 ? server_->bind_to_any_port(host.c_str())
                               : (server_->bind_to_port(host.c_str(), wanted) ? wanted : -1);
  if (port <= 0) {
    throw std::runtime_error("cannot serve the dashboard on " + options.listen +
                             " (the address is in use or not this host's); choose another "
                             "address with --http");
  }
  address_ = host + ":" + std::to_string(port);
  h->news_thread = std::thread([h] { h->publish_news(); });
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  // Until its loop runs: a stop() before that would be missed, and the loop run on unstopped.
  while (!server_->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

Dashboard::~Dashboard() {
  handlers_->stop_news();  // the event streams end, so that their workers can be joined
  server_->stop();         // ends listen_after_bind and its worker threads before the handlers go
  if (thread_.joinable()) thread_.join();
}

}  // namespace seek::aggregate
