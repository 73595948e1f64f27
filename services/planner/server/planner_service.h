#pragma once
// seek.v1.Planner: fit, plan and score, stateless. Every call is validated in the conversion
// layer before any work, logged in one line and counted in the metrics.

#include <cstddef>

#include "seek/v1/planner.grpc.pb.h"
#include "services/rpc/call.h"

namespace seek::server {

// Documented request limits (RESOURCE_EXHAUSTED beyond them). The planner core has its own
// (samples, waypoints); the message size limit is the server's.
struct ServiceLimits {
  std::size_t max_demonstrations = 1000;
  std::size_t max_samples = 10'000'000;  // over all demonstrations of one fit
};

class PlannerService final : public v1::Planner::Service {
 public:
  PlannerService(rpc::CallShell shell, ServiceLimits limits) : shell_(shell), limits_(limits) {}

  grpc::Status FitSkill(grpc::ServerContext* context, const v1::FitSkillRequest* request,
                        v1::Skill* reply) override;
  grpc::Status UploadDemonstrations(grpc::ServerContext* context,
                                    grpc::ServerReader<v1::DemonstrationChunk>* reader,
                                    v1::Skill* reply) override;
  grpc::Status PlanSearch(grpc::ServerContext* context, const v1::PlanRequest* request,
                          v1::SearchPlan* reply) override;
  grpc::Status ScorePlan(grpc::ServerContext* context, const v1::ScoreRequest* request,
                         v1::ScoreReply* reply) override;
  grpc::Status RefineSkill(grpc::ServerContext* context, const v1::RefineRequest* request,
                           v1::Skill* reply) override;

 private:
  rpc::CallShell shell_;
  ServiceLimits limits_;
};

}  // namespace seek::server
