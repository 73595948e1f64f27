// libFuzzer target: every gRPC request type of seek-planner and seek-aggregator, sent over
// loopback to the real services (PlannerServer, and AggregatorServer on a SQLite file in a
// fleet of its own). The input's first line names the method; the rest is its request as
// protobuf JSON (UploadDemonstrations: one DemonstrationChunk per line). Whatever the bytes,
// every call ends in a status a client can act on; INTERNAL (a bug in seek) or UNKNOWN aborts.

#include <google/protobuf/message.h>
#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "seek/v1/aggregator.grpc.pb.h"
#include "seek/v1/planner.grpc.pb.h"
#include "services/aggregator/aggregator_server.h"
#include "services/base/error.h"
#include "services/planner/convert/json.h"
#include "services/planner/server/planner_server.h"
#include "services/rpc/client_channel.h"

namespace {

struct Services {
  std::unique_ptr<seek::server::PlannerServer> planner;
  std::unique_ptr<seek::aggregate::AggregatorServer> aggregator;
  std::unique_ptr<seek::v1::Planner::Stub> planner_stub;
  std::unique_ptr<seek::v1::Aggregator::Stub> aggregator_stub;
};

Services* services = nullptr;

// A fleet no other process joins: loopback, and a discovery tag of this process's own.
std::string private_dds_config() {
  return "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/>"
         "</Interfaces></General><Discovery><Tag>seek-fuzz-" +
         std::to_string(getpid()) + "</Tag></Discovery></Domain></CycloneDDS>";
}

bool parse(const std::string& text, google::protobuf::Message* request) {
  try {
    seek::convert::from_json(text, "fuzz.json", request);
    return true;
  } catch (const seek::InputError&) {
    return false;  // not a request a client could send
  }
}

template <class Request, class Reply, class Stub, class Method>
grpc::Status call(Stub& stub, Method method, const std::string& text) {
  Request request;
  if (!parse(text, &request)) return grpc::Status::OK;
  grpc::ClientContext context;
  seek::rpc::set_deadline(context, 5);
  Reply reply;
  return (stub.*method)(&context, request, &reply);
}

grpc::Status upload(const std::string& text) {
  std::vector<seek::v1::DemonstrationChunk> chunks;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (!parse(line, &chunks.emplace_back())) return grpc::Status::OK;
  }
  grpc::ClientContext context;
  seek::rpc::set_deadline(context, 5);
  seek::v1::Skill skill;
  auto writer = services->planner_stub->UploadDemonstrations(&context, &skill);
  for (const auto& chunk : chunks) {
    if (!writer->Write(chunk)) break;  // the server has answered already
  }
  writer->WritesDone();
  return writer->Finish();
}

grpc::Status dispatch(const std::string& method, const std::string& text) {
  using namespace seek::v1;
  Planner::Stub& planner = *services->planner_stub;
  Aggregator::Stub& aggregator = *services->aggregator_stub;
  if (method == "FitSkill")
    return call<FitSkillRequest, Skill>(planner, &Planner::Stub::FitSkill, text);
  if (method == "UploadDemonstrations") return upload(text);
  if (method == "PlanSearch")
    return call<PlanRequest, SearchPlan>(planner, &Planner::Stub::PlanSearch, text);
  if (method == "ScorePlan")
    return call<ScoreRequest, ScoreReply>(planner, &Planner::Stub::ScorePlan, text);
  if (method == "RefineSkill")
    return call<RefineRequest, Skill>(planner, &Planner::Stub::RefineSkill, text);
  if (method == "GetStats")
    return call<StatsRequest, StatsReply>(aggregator, &Aggregator::Stub::GetStats, text);
  if (method == "ListTrials")
    return call<ListTrialsRequest, ListTrialsReply>(aggregator, &Aggregator::Stub::ListTrials,
                                                    text);
  if (method == "ListRobots")
    return call<ListRobotsRequest, ListRobotsReply>(aggregator, &Aggregator::Stub::ListRobots,
                                                    text);
  if (method == "PublishSkill")
    return call<PublishSkillRequest, SkillVersion>(aggregator, &Aggregator::Stub::PublishSkill,
                                                   text);
  if (method == "ListSkills")
    return call<ListSkillsRequest, ListSkillsReply>(aggregator, &Aggregator::Stub::ListSkills,
                                                    text);
  if (method == "GetSkill")
    return call<GetSkillRequest, Skill>(aggregator, &Aggregator::Stub::GetSkill, text);
  return grpc::Status::OK;  // not a method of seek's
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);  // a line per call would drown the fuzzer's own
  const std::string folder = "/tmp/seek_service_fuzz_" + std::to_string(getpid());
  std::filesystem::create_directories(folder);
  services = new Services;
  seek::server::ServerOptions planner;
  planner.listen = "127.0.0.1:0";
  planner.max_message_bytes = 1 << 20;
  services->planner = std::make_unique<seek::server::PlannerServer>(planner);
  seek::aggregate::AggregatorOptions aggregator;
  aggregator.listen = "127.0.0.1:0";
  aggregator.database = folder + "/trials.db";
  aggregator.listener.fleet.fleet = "fuzz";
  aggregator.listener.fleet.config = private_dds_config();
  services->aggregator = std::make_unique<seek::aggregate::AggregatorServer>(aggregator);
  const seek::rpc::ClientTls plaintext;
  services->planner_stub = seek::v1::Planner::NewStub(
      seek::rpc::open_client_channel(services->planner->address(), plaintext));
  services->aggregator_stub = seek::v1::Aggregator::NewStub(
      seek::rpc::open_client_channel(services->aggregator->address(), plaintext));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t newline = input.find('\n');
  if (newline == std::string::npos) return 0;
  const std::string method = input.substr(0, newline);
  const grpc::Status status = dispatch(method, input.substr(newline + 1));
  if (status.error_code() == grpc::StatusCode::INTERNAL ||
      status.error_code() == grpc::StatusCode::UNKNOWN) {
    std::fprintf(stderr, "service_request_fuzzer: %s answered %d: %s\n", method.c_str(),
                 static_cast<int>(status.error_code()), status.error_message().c_str());
    std::abort();
  }
  return 0;
}
