#pragma once
// A service run as several replicas, as its clients see it. The address is one target or
// several joined by commas ("10.0.0.2:50051,10.0.0.3:50051"); each is HOST:PORT or a gRPC target
// URI ("dns:///planner:50051", which may resolve to several addresses). Every replica gets its
// own channel, balanced round robin over what its name resolves to, so one replica's outage is
// one channel's failure. Calls go to the replicas in turn; a caller retrying an idempotent call
// moves on to the next replica rather than waiting on the one that failed, and a replica whose
// call failed is passed over for a while (a hung one costs one deadline, not one per call).

#include <grpcpp/channel.h>
#include <grpcpp/support/status.h>

#include <chrono>
#include <memory>
#include <mutex>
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
  // The replica a new call goes to: the next in turn that is neither resting after a failure
  // nor known by gRPC to be failing (it keeps reconnecting those in the background), or simply
  // the next in turn if every replica is.
  std::size_t next();
  // A call on replica `i` failed as another replica's might not (worth_another_replica): it
  // rests for 1 s, twice as long at each further failure up to 30 s, until a call succeeds.
  void failed(std::size_t i);
  void succeeded(std::size_t i);
  bool resting(std::size_t i) const;
  const std::shared_ptr<grpc::Channel>& channel(std::size_t i) const { return channels_.at(i); }
  const std::string& address(std::size_t i) const { return addresses_.at(i); }

 private:
  std::vector<std::string> addresses_;
  std::vector<std::shared_ptr<grpc::Channel>> channels_;
  using Clock = std::chrono::steady_clock;
  mutable std::mutex mutex_;  // callers' threads; never the real-time loop
  std::size_t next_ = 0;
  std::vector<Clock::time_point> rest_until_;
  std::vector<Clock::duration> rest_;
};

}  // namespace seek::rpc
