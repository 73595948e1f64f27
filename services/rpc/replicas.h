#pragma once
// A service run as several replicas, as its clients see it. The address is one target or
// several joined by commas ("10.0.0.2:50051,10.0.0.3:50051"); each is HOST:PORT or a gRPC target
// URI ("dns:///planner:50051", which may resolve to several addresses). Every replica gets its
// own channel, balanced round robin over what its name resolves to, so one replica's outage is
// one channel's failure. Calls go to the replicas in turn; a caller retrying an idempotent call
// moves on to the next replica rather than waiting on the one that failed.

#include <grpcpp/channel.h>
#include <grpcpp/support/status.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "services/rpc/client_channel.h"

namespace seek::rpc {

// The replicas in `addresses`, in order. Throws InputError(field, ...) for an empty entry, a
// HOST:PORT without a port or with one outside 1-65535, or a replica named twice.
std::vector<std::string> split_replicas(const std::string& addresses, const std::string& field);

// Whether a failed call may succeed on another replica (or later): the replica was unreachable,
// too slow, overloaded or broke. A refused request (invalid, beyond a limit, not allowed) would
// be refused by every replica.
bool worth_another_replica(grpc::StatusCode code);

class Replicas {
 public:
  // Throws InputError as split_replicas and open_client_channel do.
  Replicas(const std::string& addresses, const ClientTls& tls, const std::string& field);

  std::size_t size() const { return channels_.size(); }
  // The replica a new call goes to: the next in turn whose channel is not known to be failing
  // (gRPC keeps reconnecting a failed one in the background), or simply the next if all are.
  std::size_t next();
  const std::shared_ptr<grpc::Channel>& channel(std::size_t i) const { return channels_.at(i); }
  const std::string& address(std::size_t i) const { return addresses_.at(i); }

 private:
  std::vector<std::string> addresses_;
  std::vector<std::shared_ptr<grpc::Channel>> channels_;
  std::atomic<std::size_t> next_{0};
};

}  // namespace seek::rpc
