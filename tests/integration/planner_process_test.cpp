// seek-planner as a process: it starts from build/bin, says where it listens, answers health
// checks and reflection, and on SIGTERM lets calls in flight finish and exits 0.

#include <gmock/gmock.h>
#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"
#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"
#include "tests/support/background_process.h"
#include "tests/support/eventually.h"
#include "tests/support/process.h"

namespace seek {
namespace {

using ::testing::HasSubstr;

// A seek-planner process with its log in a file; stopped (SIGKILL) if the test does not.
class PlannerProcess : public testing::ServiceProcess {
 public:
  explicit PlannerProcess(const std::string& dir)
      : ServiceProcess({testing::binary("seek-planner"), "--listen", "127.0.0.1:0", "--metrics",
                        "127.0.0.1:0"},
                       dir + "/planner.log") {}
};

std::string fit_example(const std::string& dir, const std::string& server) {
  const std::string demos = std::string(SEEK_SOURCE_DIR) + "/clients/data/demos/peg2d/";
  const auto fit =
      testing::run_process({testing::binary("seekctl"), "fit", demos + "teacher_a_north.csv",
                            demos + "teacher_b_west.csv", "--wrench", "fx,fy", "-q", "--server",
                            server, "-o", dir + "/skill.json"});
  EXPECT_EQ(fit.exit_code, 0) << fit.err;
  return dir + "/skill.json";
}

TEST(PlannerProcess, StartsAnswersHealthAndReflectionAndStopsCleanly) {
  const std::string dir = testing::scratch_directory("PlannerProcess.Starts");
  PlannerProcess planner(dir);
  ASSERT_FALSE(planner.address().empty()) << planner.log();

  const auto health =
      testing::run_process({testing::binary("seekctl"), "health", "--server", planner.address()});
  EXPECT_EQ(health.exit_code, 0) << health.err;
  EXPECT_THAT(health.out, HasSubstr("(server): SERVING"));
  const auto planner_health =
      testing::run_process({testing::binary("seekctl"), "health", "--server", planner.address(),
                            "--service", "seek.v1.Planner"});
  EXPECT_EQ(planner_health.exit_code, 0) << planner_health.err;
  EXPECT_THAT(planner_health.out, HasSubstr("seek.v1.Planner: SERVING"));

  // Reflection lists the Planner and health services.
  {
    auto channel = grpc::CreateChannel(planner.address(), grpc::InsecureChannelCredentials());
    auto reflection = grpc::reflection::v1alpha::ServerReflection::NewStub(channel);
    grpc::ClientContext context;
    auto stream = reflection->ServerReflectionInfo(&context);
    grpc::reflection::v1alpha::ServerReflectionRequest request;
    request.set_list_services("");
    ASSERT_TRUE(stream->Write(request));
    grpc::reflection::v1alpha::ServerReflectionResponse response;
    ASSERT_TRUE(stream->Read(&response));
    std::vector<std::string> services;
    for (const auto& s : response.list_services_response().service()) services.push_back(s.name());
    EXPECT_THAT(services, ::testing::Contains("seek.v1.Planner"));
    EXPECT_THAT(services, ::testing::Contains("grpc.health.v1.Health"));
    stream->WritesDone();
    EXPECT_FALSE(stream->Read(&response));
    EXPECT_TRUE(stream->Finish().ok());
  }

  // Plans through seekctl --server, and the metrics count them.
  const std::string skill = fit_example(dir, planner.address());
  EXPECT_EQ(testing::run_process(
                {testing::binary("seekctl"), "plan", skill, "--server", planner.address(), "-q"})
                .exit_code,
            0);
  const auto metrics =
      testing::run_process({"/usr/bin/curl", "-s", "http://" + planner.metrics() + "/metrics"});
  EXPECT_THAT(metrics.out,
              HasSubstr("grpc_server_handled_total{grpc_code=\"OK\",grpc_method=\"PlanSearch\""));
  EXPECT_THAT(metrics.out, HasSubstr("grpc_server_handling_seconds_bucket"));

  EXPECT_EQ(planner.terminate(), 0);
  EXPECT_THAT(planner.log(), HasSubstr("seek-planner stopped"));
  EXPECT_THAT(planner.log(), HasSubstr("method=PlanSearch status=OK"));
}

TEST(PlannerProcess, SigtermLetsACallInFlightFinish) {
  const std::string dir = testing::scratch_directory("PlannerProcess.Sigterm");
  PlannerProcess planner(dir);
  ASSERT_FALSE(planner.address().empty()) << planner.log();
  const std::string skill = fit_example(dir, planner.address());
  std::thread client([&] {
    const auto r = testing::run_process({testing::binary("seekctl"), "plan", skill, "--server",
                                         planner.address(), "--planner", "ergodic", "--iterations",
                                         "300", "-q", "-o", dir + "/plan.json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
  });
  // SIGTERM once the call is in flight, as the planner's metrics say.
  const std::regex started("grpc_server_started_total\\{[^}]*PlanSearch[^}]*\\} [1-9]");
  ASSERT_TRUE(testing::eventually(
      [&] {
        const auto metrics = testing::run_process(
            {"/usr/bin/curl", "-s", "http://" + planner.metrics() + "/metrics"});
        return std::regex_search(metrics.out, started);
      },
      std::chrono::seconds(20), "PlanSearch in flight"));
  EXPECT_EQ(planner.terminate(), 0);
  client.join();
  EXPECT_THAT(planner.log(), HasSubstr("NOT_SERVING"));
  EXPECT_THAT(planner.log(), HasSubstr("method=PlanSearch status=OK"));
}

TEST(PlannerProcess, SeekctlGivesTheSameResultsRemotelyAsInProcess) {
  const std::string dir = testing::scratch_directory("PlannerProcess.Same");
  PlannerProcess planner(dir);
  ASSERT_FALSE(planner.address().empty()) << planner.log();
  const std::string skill = fit_example(dir, planner.address());
  const std::string seekctl = testing::binary("seekctl");
  // The same skill fitted in-process.
  const std::string demos = std::string(SEEK_SOURCE_DIR) + "/clients/data/demos/peg2d/";
  ASSERT_EQ(testing::run_process({seekctl, "fit", demos + "teacher_a_north.csv",
                                  demos + "teacher_b_west.csv", "--wrench", "fx,fy", "-q", "-o",
                                  dir + "/local_skill.json"})
                .exit_code,
            0);
  std::ifstream a(skill), b(dir + "/local_skill.json");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}),
            std::string(std::istreambuf_iterator<char>(b), {}));

  for (const std::vector<std::string>& options :
       {std::vector<std::string>{"--samples", "400", "--seed", "9"},
        std::vector<std::string>{"--planner", "ergodic", "--algorithm", "smc"},
        std::vector<std::string>{"--planner", "spiral"}}) {
    std::vector<std::string> local = {seekctl, "plan", skill, "-q", "-o", dir + "/local.json"};
    std::vector<std::string> remote = {
        seekctl, "plan", skill, "-q", "-o", dir + "/remote.json", "--server", planner.address()};
    local.insert(local.end(), options.begin(), options.end());
    remote.insert(remote.end(), options.begin(), options.end());
    ASSERT_EQ(testing::run_process(local).exit_code, 0);
    ASSERT_EQ(testing::run_process(remote).exit_code, 0);
    std::ifstream l(dir + "/local.json"), r(dir + "/remote.json");
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(l), {}),
              std::string(std::istreambuf_iterator<char>(r), {}))
        << options[1];
  }

  // Bad input: exit 2 with the option named; an unreachable server: exit 1 with what to do.
  const auto bad = testing::run_process(
      {seekctl, "plan", skill, "--samples", "1", "--server", planner.address()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--samples: 1 is too few"));
  const auto over = testing::run_process(
      {seekctl, "plan", skill, "--samples", "30000", "--server", planner.address()});
  EXPECT_EQ(over.exit_code, 2);
  const auto away =
      testing::run_process({seekctl, "plan", skill, "--server", "127.0.0.1:1", "--timeout", "2"});
  EXPECT_EQ(away.exit_code, 1);
  EXPECT_THAT(away.err, HasSubstr("is it running? Start it with build/bin/seek-planner"));
  const auto slow = testing::run_process({seekctl, "plan", skill, "--server", planner.address(),
                                          "--planner", "ergodic", "--iterations", "100000",
                                          "--steps", "5000", "--timeout", "0.3"});
  EXPECT_EQ(slow.exit_code, 1);
  EXPECT_THAT(slow.err, HasSubstr("raise --timeout"));
}

TEST(PlannerProcess, ABusyPortIsAClearError) {
  const std::string dir = testing::scratch_directory("PlannerProcess.Busy");
  PlannerProcess first(dir);
  ASSERT_FALSE(first.address().empty());
  const auto second = testing::run_process(
      {testing::binary("seek-planner"), "--listen", first.address(), "--metrics", "off"});
  EXPECT_EQ(second.exit_code, 1);
  EXPECT_THAT(second.err, HasSubstr("cannot listen on " + first.address()));
}

}  // namespace
}  // namespace seek
