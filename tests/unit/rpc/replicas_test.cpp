// A service's replicas as a client sees them: the address list is checked by name before any
// call, and calls made in turn reach every live replica, a dead one's share going elsewhere.

#include "services/rpc/replicas.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "grpc/health/v1/health.grpc.pb.h"
#include "services/base/error.h"
#include "services/rpc/grpc_host.h"

namespace seek::rpc {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string error_of(const std::string& addresses) {
  try {
    split_replicas(addresses, "planner");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Replicas, AddressListsSplitInOrder) {
  EXPECT_THAT(split_replicas("10.0.0.2:50051", "planner"), ElementsAre("10.0.0.2:50051"));
  EXPECT_THAT(split_replicas("a:1, b:2 ,[::1]:3", "planner"), ElementsAre("a:1", "b:2", "[::1]:3"));
  EXPECT_THAT(split_replicas("dns:///planner:50051", "planner"),
              ElementsAre("dns:///planner:50051"));
}

TEST(Replicas, BadAddressListsNameTheReplica) {
  EXPECT_THAT(error_of("a:1,,b:2"), HasSubstr("planner (replica 2): is empty"));
  EXPECT_THAT(error_of("a:1,b"), HasSubstr("planner (replica 2): 'b' is not HOST:PORT"));
  EXPECT_THAT(error_of("a:0"), HasSubstr("port in 1-65535"));
  EXPECT_THAT(error_of("a:65536"), HasSubstr("port in 1-65535"));
  EXPECT_THAT(error_of("a:5x"), HasSubstr("is not HOST:PORT"));
  EXPECT_THAT(error_of(":50051"), HasSubstr("is not HOST:PORT"));
  EXPECT_THAT(error_of("a:1,a:1"), HasSubstr("planner (replica 2): 'a:1' is named twice"));
}

TEST(Replicas, OnlyFailuresAnotherReplicaMightNotHaveAreRetried) {
  EXPECT_TRUE(worth_another_replica(grpc::StatusCode::UNAVAILABLE));
  EXPECT_TRUE(worth_another_replica(grpc::StatusCode::DEADLINE_EXCEEDED));
  EXPECT_FALSE(worth_another_replica(grpc::StatusCode::INVALID_ARGUMENT));
  EXPECT_FALSE(worth_another_replica(grpc::StatusCode::RESOURCE_EXHAUSTED));
  EXPECT_FALSE(worth_another_replica(grpc::StatusCode::PERMISSION_DENIED));
}

bool serving(Replicas& replicas, std::size_t i) {
  auto stub = grpc::health::v1::Health::NewStub(replicas.channel(i));
  grpc::ClientContext context;
  set_deadline(context, 2);
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  return stub->Check(&context, request, &response).ok();
}

TEST(Replicas, CallsInTurnReachEveryReplicaAndADeadOneFailsAlone) {
  HostOptions options;
  options.listen = "127.0.0.1:0";
  auto first = std::make_unique<GrpcHost>(options, std::vector<grpc::Service*>{}, "seek.test",
                                          nullptr, "rpc_tests");
  GrpcHost second(options, {}, "seek.test", nullptr, "rpc_tests");
  Replicas replicas(first->address() + "," + second.address(), {}, "planner");
  ASSERT_EQ(replicas.size(), 2u);
  EXPECT_EQ(replicas.address(1), second.address());
  std::vector<std::size_t> order;
  for (int i = 0; i < 4; ++i) order.push_back(replicas.next());
  EXPECT_THAT(order, ElementsAre(0, 1, 0, 1));
  EXPECT_TRUE(serving(replicas, 0));
  EXPECT_TRUE(serving(replicas, 1));
  first->shutdown(std::chrono::milliseconds(0));
  first.reset();
  EXPECT_FALSE(serving(replicas, 0));
  EXPECT_TRUE(serving(replicas, 1));
}

TEST(Replicas, AReplicaThatFailedRestsUntilOneOfItsCallsSucceeds) {
  HostOptions options;
  options.listen = "127.0.0.1:0";
  GrpcHost first(options, {}, "seek.test", nullptr, "rpc_tests");
  GrpcHost second(options, {}, "seek.test", nullptr, "rpc_tests");
  Replicas replicas(first.address() + "," + second.address(), {}, "planner");
  replicas.failed(0);
  EXPECT_TRUE(replicas.resting(0));
  std::vector<std::size_t> order;
  for (int i = 0; i < 3; ++i) order.push_back(replicas.next());
  EXPECT_THAT(order, ElementsAre(1, 1, 1));
  replicas.failed(1);  // every replica resting: calls still go somewhere, in turn
  order.clear();
  for (int i = 0; i < 2; ++i) order.push_back(replicas.next());
  EXPECT_THAT(order, ::testing::UnorderedElementsAre(0, 1));
  replicas.succeeded(0);
  EXPECT_FALSE(replicas.resting(0));
  EXPECT_EQ(replicas.next(), 0u);
  EXPECT_EQ(replicas.next(), 0u);  // replica 1 still rests
}

}  // namespace
}  // namespace seek::rpc
