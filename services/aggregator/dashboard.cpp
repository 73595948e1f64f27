#include "services/aggregator/dashboard.h"

#include <CivetServer.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>

#include "services/aggregator/dashboard_assets.h"
#include "services/aggregator/dashboard_query.h"
#include "services/base/error.h"
#include "services/plot/figures.h"
#include "services/records/outcome_classes.h"
#include "services/records/statistics.h"
#include "services/records/trace_csv.h"

namespace seek::aggregate {
namespace {

struct Reply {
  int status = 200;
  std::string type = "application/json";
  std::string body;
};

const char* reason(int status) {
  switch (status) {
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 404:
      return "Not Found";
    case 500:
      return "Internal Server Error";
    case 503:
      return "Service Unavailable";
    default:
      return "Error";
  }
}

void send(mg_connection* connection, const Reply& reply) {
  // The page fetches only from its own origin; nothing is cached, every poll is fresh.
  mg_printf(connection,
            "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\n"
            "Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\n"
            "Content-Security-Policy: default-src 'self'; img-src 'self' data:\r\n"
            "Connection: close\r\n\r\n",
            reply.status, reason(reply.status), reply.type.c_str(), reply.body.size());
  mg_write(connection, reply.body.data(), reply.body.size());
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
std::optional<std::string> parameter(mg_connection* connection, const std::string& name) {
  const mg_request_info* info = mg_get_request_info(connection);
  if (info->query_string == nullptr) return std::nullopt;
  std::string value(4096, '\0');
  const int n = mg_get_var(info->query_string, std::strlen(info->query_string), name.c_str(),
                           value.data(), value.size());
  if (n == -2) throw InputError(name, "is over 4096 characters");
  if (n < 0) return std::nullopt;
  value.resize(static_cast<std::size_t>(n));
  return value;
}

}  // namespace

struct Dashboard::Handlers {
  class Route : public CivetHandler {
   public:
    explicit Route(std::function<Reply(mg_connection*)> serve) : serve_(std::move(serve)) {}
    bool handleGet(CivetServer*, mg_connection* connection) override {
      Reply reply;
      try {
        reply = serve_(connection);
      } catch (const InputError& e) {
        reply = error(400, e.what());
      } catch (const std::runtime_error& e) {
        reply =
            error(503, std::string("the trial store cannot be read now (") + e.what() + "); retry");
      } catch (const std::exception& e) {
        spdlog::error("dashboard: {}", e.what());
        reply = error(500, e.what());
      }
      send(connection, reply);
      return true;
    }

   private:
    std::function<Reply(mg_connection*)> serve_;
  };

  Handlers(const DashboardOptions& o, const TrialStore& s, RobotsSource r)
      : options(o), store(s), robots(std::move(r)) {}

  Reply page(mg_connection* connection) const {
    const std::string uri = mg_get_request_info(connection)->local_uri;
    for (const Asset& asset : dashboard_assets()) {
      if (uri == asset.path || (uri == "/" && asset.path == std::string("/index.html")))
        return {200, content_type(asset.path), std::string(asset.content)};
    }
    return error(404, "no page " + uri + "; the dashboard is at /");
  }

  Reply about(mg_connection*) const {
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

  Reply robots_json(mg_connection*) const {
    v1::ListRobotsReply reply;
    for (auto& r : robots()) *reply.add_robots() = std::move(r);
    return {200, "application/json", json_of(reply)};
  }

  Reply stats_json(mg_connection* connection) const {
    const v1::StatsRequest request = stats_request_from_query(
        [&](const std::string& name) { return parameter(connection, name); });
    return {200, "application/json", json_of(store.stats(request))};
  }

  Reply trials_json(mg_connection* connection) const {
    const v1::ListTrialsRequest request = trials_request_from_query(
        [&](const std::string& name) { return parameter(connection, name); });
    v1::ListTrialsReply reply;
    for (auto& r : store.select(request.filter(), request.limit()))
      *reply.add_trials() = std::move(r);
    return {200, "application/json", json_of(reply)};
  }

  Reply trace(mg_connection* connection) const {
    const std::optional<std::string> trial = parameter(connection, "trial");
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

  DashboardOptions options;
  const TrialStore& store;
  RobotsSource robots;
  std::vector<std::unique_ptr<Route>> routes;
};

Dashboard::Dashboard(const DashboardOptions& options, const TrialStore& store, RobotsSource robots)
    : handlers_(std::make_unique<Handlers>(options, store, std::move(robots))) {
  const std::vector<std::string> settings = {
      "listening_ports", options.listen, "num_threads", "4", "request_timeout_ms", "10000"};
  CivetCallbacks callbacks;  // civetweb's own complaints go to the log, not nowhere
  callbacks.log_message = [](const mg_connection*, const char* message) {
    spdlog::warn("dashboard: {}", message);
    return 1;
  };
  try {
    server_ = std::make_unique<CivetServer>(settings, &callbacks);
  } catch (const CivetException& e) {
    throw std::runtime_error("cannot serve the dashboard on " + options.listen + " (" + e.what() +
                             "); choose another address with --http");
  }
  auto route = [&](const std::string& uri, Reply (Handlers::*serve)(mg_connection*) const) {
    Handlers* h = handlers_.get();
    h->routes.push_back(std::make_unique<Handlers::Route>(
        [h, serve](mg_connection* connection) { return (h->*serve)(connection); }));
    server_->addHandler(uri, h->routes.back().get());
  };
  route("/", &Handlers::page);
  route("/api/about", &Handlers::about);
  route("/api/robots", &Handlers::robots_json);
  route("/api/stats", &Handlers::stats_json);
  route("/api/trials", &Handlers::trials_json);
  route("/trace.svg", &Handlers::trace);
  const std::vector<int> ports = server_->getListeningPorts();
  address_ = options.listen.substr(0, options.listen.rfind(':')) + ":" +
             std::to_string(ports.empty() ? 0 : ports.front());
}

Dashboard::~Dashboard() {
  server_.reset();  // stops its threads before the handlers go
}

}  // namespace seek::aggregate
