#include "services/aggregator/aggregator_server.h"

#include <spdlog/fmt/fmt.h>

#include "services/aggregator/statistics.h"
#include "services/rpc/call.h"

namespace seek::aggregate {
namespace {

// The store is the aggregator's one dependency: failing to read it is UNAVAILABLE, not a bug.
template <class F>
auto from_store(F&& read) {
  try {
    return read();
  } catch (const std::runtime_error& e) {
    throw rpc::UnavailableError(std::string("the trial store cannot be read now (") + e.what() +
                                "); retry");
  }
}

}  // namespace

grpc::Status AggregatorService::GetStats(grpc::ServerContext* context,
                                         const v1::StatsRequest* request, v1::StatsReply* reply) {
  return rpc::handle_call(
      &metrics_, context, rpc::CallRecord("GetStats", request->ByteSizeLong()),
      [&](rpc::CallRecord& record) {
        validate(*request);
        const auto records = from_store([&] { return store_.select(request->filter()); });
        *reply = summarise(records, *request);
        record.reply_bytes = reply->ByteSizeLong();
        record.details = fmt::format(" trials={} rows={}", reply->trials(), reply->rows_size());
      });
}

grpc::Status AggregatorService::ListTrials(grpc::ServerContext* context,
                                           const v1::ListTrialsRequest* request,
                                           v1::ListTrialsReply* reply) {
  return rpc::handle_call(
      &metrics_, context, rpc::CallRecord("ListTrials", request->ByteSizeLong()),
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
  return rpc::handle_call(&metrics_, context,
                          rpc::CallRecord("ListRobots", request->ByteSizeLong()),
                          [&](rpc::CallRecord& record) {
                            for (auto& r : listener_.robots()) *reply->add_robots() = std::move(r);
                            record.reply_bytes = reply->ByteSizeLong();
                          });
}

AggregatorServer::AggregatorServer(const AggregatorOptions& options)
    : metrics_(kAggregatorServiceName),
      store_(std::make_unique<TrialStore>(options.database)),
      listener_(std::make_unique<FleetListener>(options.listener, *store_, *metrics_.registry())),
      service_(std::make_unique<AggregatorService>(*store_, *listener_, metrics_)),
      host_(std::make_unique<rpc::GrpcHost>(options, std::vector<grpc::Service*>{service_.get()},
                                            kAggregatorServiceName, metrics_.registry(),
                                            "seek-aggregator")) {}

AggregatorServer::~AggregatorServer() {
  host_.reset();  // no calls in flight before the store goes
  service_.reset();
  listener_.reset();
}

}  // namespace seek::aggregate
