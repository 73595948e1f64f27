#pragma once
// What tests ask a seek-aggregator over gRPC on loopback.

#include <grpcpp/create_channel.h>

#include <chrono>
#include <set>
#include <string>

#include "seek/v1/aggregator.grpc.pb.h"

namespace seek::testing {

// Every trial id the aggregator's store holds, as ListTrials gives them (at most 1000); empty
// if the call fails.
inline std::multiset<std::string> stored_trial_ids(const std::string& address) {
  auto stub =
      v1::Aggregator::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  v1::ListTrialsRequest request;
  request.set_limit(1000);
  v1::ListTrialsReply reply;
  std::multiset<std::string> ids;
  if (!stub->ListTrials(&context, request, &reply).ok()) return ids;
  for (const auto& r : reply.trials()) ids.insert(r.trial_id());
  return ids;
}

}  // namespace seek::testing
