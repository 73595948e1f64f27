#pragma once
// The seek-aggregator server: the trial store, the fleet listener and the Aggregator gRPC
// service in a GrpcHost (health, reflection, TLS, metrics). main and the tests run this object.

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "seek/v1/aggregator.grpc.pb.h"
#include "services/aggregator/dashboard.h"
#include "services/aggregator/fleet_listener.h"
#include "services/aggregator/list_limits.h"
#include "services/aggregator/skill_registry.h"
#include "services/aggregator/trial_store.h"
#include "services/rpc/call.h"
#include "services/rpc/call_metrics.h"
#include "services/rpc/grpc_host.h"

namespace seek::aggregate {

inline constexpr const char* kAggregatorServiceName = "seek.v1.Aggregator";

class AggregatorService final : public v1::Aggregator::Service {
 public:
  AggregatorService(const TrialStore& store, SkillRegistry& skills, const FleetListener& listener,
                    rpc::CallShell shell)
      : store_(store), skills_(skills), listener_(listener), shell_(shell) {}
  grpc::Status GetStats(grpc::ServerContext* context, const v1::StatsRequest* request,
                        v1::StatsReply* reply) override;
  grpc::Status ListTrials(grpc::ServerContext* context, const v1::ListTrialsRequest* request,
                          v1::ListTrialsReply* reply) override;
  grpc::Status ListRobots(grpc::ServerContext* context, const v1::ListRobotsRequest* request,
                          v1::ListRobotsReply* reply) override;
  grpc::Status PublishSkill(grpc::ServerContext* context, const v1::PublishSkillRequest* request,
                            v1::SkillVersion* reply) override;
  grpc::Status ListSkills(grpc::ServerContext* context, const v1::ListSkillsRequest* request,
                          v1::ListSkillsReply* reply) override;
  grpc::Status GetSkill(grpc::ServerContext* context, const v1::GetSkillRequest* request,
                        v1::Skill* reply) override;

 private:
  const TrialStore& store_;
  SkillRegistry& skills_;
  const FleetListener& listener_;
  rpc::CallShell shell_;
};

struct AggregatorOptions : rpc::HostOptions {
  std::string database = "seek-aggregator.db";  // a SQLite file or a postgresql:// URI
  ListenerSettings listener;
  DashboardOptions dashboard;  // listen empty: no dashboard
};

class AggregatorServer {
 public:
  // Opens the store, joins the fleet, starts serving. Throws std::runtime_error naming the cause.
  explicit AggregatorServer(const AggregatorOptions& options);
  ~AggregatorServer();

  int port() const { return host_->port(); }
  const std::string& address() const { return host_->address(); }
  const std::string& metrics_address() const { return host_->metrics_address(); }
  const TrialStore& store() const { return *store_; }
  const FleetListener& listener() const { return *listener_; }
  // HOST:PORT of the dashboard; empty when it is off.
  std::string dashboard_address() const { return dashboard_ ? dashboard_->address() : ""; }
  FleetListener::Counts counts() const { return listener_->counts(); }
  void shutdown(std::chrono::milliseconds grace) { host_->shutdown(grace); }
  void wait() { host_->wait(); }

 private:
  rpc::CallMetrics metrics_;
  std::unique_ptr<TrialStore> store_;
  std::unique_ptr<SkillRegistry> skills_;
  std::unique_ptr<FleetListener> listener_;
  std::unique_ptr<AggregatorService> service_;
  std::unique_ptr<rpc::GrpcHost> host_;
  std::unique_ptr<Dashboard> dashboard_;
  // Health follows the store: NOT_SERVING while it cannot be reached.
  void watch_store();
  std::mutex watch_mutex_;
  std::condition_variable watch_wake_;
  bool watch_stop_ = false;
  std::thread store_watch_;
};

}  // namespace seek::aggregate
