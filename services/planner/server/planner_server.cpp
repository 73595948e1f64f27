#include "services/planner/server/planner_server.h"

namespace seek::server {

PlannerServer::PlannerServer(const ServerOptions& options)
    : metrics_(kPlannerServiceName),
      service_({&metrics_, options.access_list.get()}, options.limits),
      host_(std::make_unique<rpc::GrpcHost>(options, std::vector<grpc::Service*>{&service_},
                                            kPlannerServiceName, metrics_.registry(),
                                            "seek-planner")) {}

}  // namespace seek::server
