#include "services/aggregator/aggregator_server.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "services/base/wall_clock.h"
#include "services/records/statistics.h"
#include "services/rpc/call.h"
#include "services/telemetry/fleet_credentials.h"

namespace seek::aggregate {
namespace {

// The store is the aggregator's one dependency: failing to read it is UNAVAILABLE, not a bug.
template <class F>
auto from_store(F&& read) {
  try {
    return read();
  } catch (const InputError&) {
    throw;  // the request's fault, not the store's
  } catch (const std::runtime_error& e) {
    throw rpc::UnavailableError(std::string("the trial store cannot be read now (") + e.what() +
                                "); retry");
  }
}

// A secure fleet's aggregator signs the skill versions it serves with its own identity.
std::unique_ptr<telemetry::IdentitySigner> registry_signer(const telemetry::FleetSettings& fleet) {
  if (!fleet.secure()) return nullptr;
  const telemetry::FleetCredentials credentials(fleet.credentials);
  credentials.require_role("aggregator", "seek-aggregator");
  return std::make_unique<telemetry::IdentitySigner>(credentials);
}

}  // namespace

grpc::Status AggregatorService::GetStats(grpc::ServerContext* context,
                                         const v1::StatsRequest* request, v1::StatsReply* reply) {
  return rpc::handle_call(
      shell_, context,
      rpc::CallRecord("GetStats", rpc::CallClass::kStatistics, request->ByteSizeLong()),
      [&](rpc::CallRecord& record) {
        records::validate(*request);
        *reply = from_store([&] { return store_.stats(*request); });
        record.reply_bytes = reply->ByteSizeLong();
        record.details = fmt::format(" trials={} rows={}", reply->trials(), reply->rows_size());
      });
}

grpc::Status AggregatorService::ListTrials(grpc::ServerContext* context,
                                           const v1::ListTrialsRequest* request,
                                           v1::ListTrialsReply* reply) {
  return rpc::handle_call(
      shell_, context,
      rpc::CallRecord("ListTrials", rpc::CallClass::kStatistics, request->ByteSizeLong()),
      [&](rpc::CallRecord& record) {
        if (request->limit() > kMaxListLimit) {
          throw LimitError("limit", fmt::format("{} is over the maximum of {}; page with "
                                                "filter.until instead",
                                                request->limit(), kMaxListLimit));
        }
        const std::uint32_t limit = request->limit() > 0 ? request->limit() : kDefaultListLimit;
        for (auto& r : from_store([&] { return store_.select(request->filter(), limit); })) {
          *reply->add_trials() = std::move(r);
        }
        record.reply_bytes = reply->ByteSizeLong();
      });
}

grpc::Status AggregatorService::ListRobots(grpc::ServerContext* context,
                                           const v1::ListRobotsRequest* request,
                                           v1::ListRobotsReply* reply) {
  return rpc::handle_call(
      shell_, context,
      rpc::CallRecord("ListRobots", rpc::CallClass::kStatistics, request->ByteSizeLong()),
      [&](rpc::CallRecord& record) {
        for (auto& r : listener_.robots()) *reply->add_robots() = std::move(r);
        record.reply_bytes = reply->ByteSizeLong();
      });
}

grpc::Status AggregatorService::PublishSkill(grpc::ServerContext* context,
                                             const v1::PublishSkillRequest* request,
                                             v1::SkillVersion* reply) {
  return rpc::handle_call(
      shell_, context,
      rpc::CallRecord("PublishSkill", rpc::CallClass::kAdmin, request->ByteSizeLong()),
      [&](rpc::CallRecord& record) {
        *reply = from_store([&] { return skills_.publish(*request, unix_seconds()); });
        record.details = fmt::format(" family={} version={} skill={}", reply->family(),
                                     reply->version(), reply->skill_id());
      });
}

grpc::Status AggregatorService::ListSkills(grpc::ServerContext* context,
                                           const v1::ListSkillsRequest* request,
                                           v1::ListSkillsReply* reply) {
  return rpc::handle_call(
      shell_, context,
      rpc::CallRecord("ListSkills", rpc::CallClass::kStatistics, request->ByteSizeLong()),
      [&](rpc::CallRecord& record) {
        for (auto& v : from_store([&] { return skills_.list(request->family()); }))
          *reply->add_versions() = std::move(v);
        record.reply_bytes = reply->ByteSizeLong();
      });
}

grpc::Status AggregatorService::GetSkill(grpc::ServerContext* context,
                                         const v1::GetSkillRequest* request, v1::Skill* reply) {
  return rpc::handle_call(
      shell_, context,
      rpc::CallRecord("GetSkill", rpc::CallClass::kStatistics, request->ByteSizeLong()),
      [&](rpc::CallRecord& record) {
        if (request->family().empty()) throw InputError("family", "is missing");
        auto skill = from_store(
            [&] { return skills_.get(request->family(), request->version(), unix_seconds()); });
        if (!skill) {
          throw rpc::NotFoundError(
              request->version() == 0
                  ? fmt::format("the registry has no skill family '{}'; publish one with "
                                "seekctl skills publish",
                                request->family())
                  : fmt::format("skill family '{}' has no version {}; seekctl skills lists them",
                                request->family(), request->version()));
        }
        *reply = std::move(*skill);
        record.details = fmt::format(" family={} skill={}", request->family(), reply->id());
        record.reply_bytes = reply->ByteSizeLong();
      });
}

AggregatorServer::AggregatorServer(const AggregatorOptions& options)
    : metrics_(kAggregatorServiceName),
      store_(open_trial_store(options.database)),
      skills_(std::make_unique<SkillRegistry>(*store_, registry_signer(options.listener.fleet))),
      listener_(std::make_unique<FleetListener>(options.listener, *store_, *metrics_.registry())),
      service_(std::make_unique<AggregatorService>(
          *store_, *skills_, *listener_, rpc::CallShell{&metrics_, options.access_list.get()})),
      host_(std::make_unique<rpc::GrpcHost>(options, std::vector<grpc::Service*>{service_.get()},
                                            kAggregatorServiceName, metrics_.registry(),
                                            "seek-aggregator")) {
  if (!options.dashboard.listen.empty()) {
    // The dashboard is served as the gRPC service is: with its certificate, client CA and
    // access list.
    DashboardOptions dashboard = options.dashboard;
    if (!options.tls_certificate_pem.empty()) {
      dashboard.tls = DashboardTls{options.tls_certificate_pem, options.tls_private_key_pem,
                                   options.tls_client_ca_pem};
      dashboard.access_list = options.access_list;
    }
    dashboard_ =
        std::make_unique<Dashboard>(dashboard, *store_, [this] { return listener_->robots(); });
  }
  if (is_postgresql_uri(options.database)) store_watch_ = std::thread([this] { watch_store(); });
}

void AggregatorServer::watch_store() {
  bool serving = true;
  std::unique_lock lock(watch_mutex_);
  while (!watch_wake_.wait_for(lock, std::chrono::seconds(1), [&] { return watch_stop_; })) {
    lock.unlock();
    const bool reachable = store_->reachable();
    lock.lock();
    if (reachable == serving) continue;
    serving = reachable;
    host_->set_serving(serving);
    if (serving) {
      spdlog::info("the trial store {} is reachable again: serving", store_->name());
    } else {
      spdlog::error("the trial store {} is unreachable: health NOT_SERVING until it is back",
                    store_->name());
    }
  }
}

AggregatorServer::~AggregatorServer() {
  if (store_watch_.joinable()) {
    {
      std::lock_guard lock(watch_mutex_);
      watch_stop_ = true;
    }
    watch_wake_.notify_all();
    store_watch_.join();
  }
  dashboard_.reset();
  host_.reset();  // no calls in flight before the store goes
  service_.reset();
  listener_.reset();
}

}  // namespace seek::aggregate
