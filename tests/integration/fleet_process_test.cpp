// The fleet as processes on loopback: agents (real seek-agents against seek-sim, and
// fleet_load's simulated ones) publish over real Cyclone DDS to a seek-aggregator process with
// a real SQLite file. Whatever is killed, the aggregate holds each journalled outcome exactly once.

#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "robot_agent/agent/journal.h"
#include "seek/v1/aggregator.grpc.pb.h"
#include "tests/support/background_process.h"
#include "tests/support/dds_config.h"
#include "tests/support/eventually.h"
#include "tests/support/process.h"

namespace seek {
namespace {

using namespace std::chrono_literals;
using testing::AgentProcess;
using testing::BackgroundProcess;
using testing::eventually;
using testing::ServiceProcess;

std::vector<std::string> aggregator_args(const std::string& db, const std::string& config) {
  return {testing::binary("seek-aggregator"),
          "--listen",
          "127.0.0.1:0",
          "--metrics",
          "off",
          "--db",
          db,
          "--fleet",
          "fleet-test",
          "--dds-config",
          config};
}

// Every trial id the aggregator holds (ListTrials pages through by `until`).
std::multiset<std::string> stored_ids(const std::string& address) {
  auto stub =
      v1::Aggregator::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 5s);
  v1::ListTrialsRequest request;
  request.set_limit(1000);
  v1::ListTrialsReply reply;
  std::multiset<std::string> ids;
  if (!stub->ListTrials(&context, request, &reply).ok()) return ids;
  for (const auto& r : reply.trials()) ids.insert(r.trial_id());
  return ids;
}

std::uint32_t stats_trials(const std::string& address) {
  auto stub =
      v1::Aggregator::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 5s);
  v1::StatsReply reply;
  return stub->GetStats(&context, v1::StatsRequest(), &reply).ok() ? reply.trials() : 0;
}

std::vector<v1::RobotStatus> robots(const std::string& address) {
  auto stub =
      v1::Aggregator::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 5s);
  v1::ListRobotsReply reply;
  if (!stub->ListRobots(&context, {}, &reply).ok()) return {};
  return {reply.robots().begin(), reply.robots().end()};
}

struct Journalled {
  std::multiset<std::string> outcomes;
  int begins = 0;
};

Journalled journalled(const std::vector<std::string>& journals) {
  Journalled j;
  for (const std::string& path : journals) {
    if (!std::filesystem::exists(path)) continue;
    for (const v1::JournalEntry& e : agent::read_journal(path)) {
      if (e.has_outcome()) j.outcomes.insert(e.outcome().trial_id());
      if (e.has_begin()) ++j.begins;
    }
  }
  return j;
}

// What the aggregator holds once it holds `want` trials; fails the test after 20 s.
std::multiset<std::string> await_stored(const std::string& address, std::size_t want) {
  std::multiset<std::string> ids;
  EXPECT_TRUE(eventually([&] { return (ids = stored_ids(address)).size() >= want; }, 20s,
                         std::to_string(want) + " trials stored"));
  return ids;
}

TEST(FleetProcess, ManyAgentProcessesAndALateAggregatorCountEveryOutcomeOnce) {
  const std::string dir = testing::scratch_directory("FleetProcess.Many");
  const std::string config = testing::dds_test_config();
  // 12 agent processes and the aggregator: more participants than Cyclone's default index limit.
  constexpr int kAgents = 12;
  std::vector<std::unique_ptr<BackgroundProcess>> agents;
  std::vector<std::string> journals;
  for (int i = 0; i < kAgents; ++i) {
    const std::string folder = dir + "/agent-" + std::to_string(i);
    const std::string prefix = "p" + std::to_string(i) + "-";
    agents.push_back(std::make_unique<BackgroundProcess>(
        std::vector<std::string>{testing::binary("fleet_load"), "--agents", "1", "--seconds", "1.2",
                                 "--outcome-period", "0.4", "--state-rate", "20", "--folder",
                                 folder, "--robot-prefix", prefix, "--fleet", "fleet-test",
                                 "--dds-config", config, "--ack-timeout", "30"},
        folder + ".log"));
    journals.push_back(folder + "/" + prefix + "0.journal");
  }
  // The aggregator joins after the outcomes were published: transient-local delivers them.
  ASSERT_TRUE(eventually(
      [&] { return journalled(journals).outcomes.size() >= static_cast<std::size_t>(3 * kAgents); },
      30s, "every simulated agent's outcomes journalled"));
  ServiceProcess aggregator(aggregator_args(dir + "/trials.db", config), dir + "/aggregator.log");
  ASSERT_FALSE(aggregator.address().empty()) << aggregator.log();
  for (int i = 0; i < kAgents; ++i) {
    EXPECT_EQ(agents[static_cast<std::size_t>(i)]->wait(), 0)
        << agents[static_cast<std::size_t>(i)]->log();
  }
  const Journalled expected = journalled(journals);
  ASSERT_GE(expected.outcomes.size(), static_cast<std::size_t>(3 * kAgents));
  EXPECT_EQ(stored_ids(aggregator.address()), expected.outcomes);
  EXPECT_EQ(stats_trials(aggregator.address()), expected.outcomes.size());
  // Every agent's last status reached the late aggregator too (transient-local, keep-last 1).
  const auto heard = robots(aggregator.address());
  EXPECT_EQ(heard.size(), static_cast<std::size_t>(kAgents));
  for (const auto& r : heard) EXPECT_EQ(r.agent_version(), SEEK_VERSION) << r.robot_id();
}

TEST(FleetProcess, KillingTheAggregatorAndAnAgentLosesAndDuplicatesNothing) {
  const std::string dir = testing::scratch_directory("FleetProcess.Kills");
  const std::string config = testing::dds_test_config();
  const std::string db = dir + "/trials.db", journal = dir + "/agent.journal";
  std::vector<std::string> agent_args = {
      "--skill",      std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/skills/example_skill.json",
      "--journal",    journal,
      "--samples",    "300",
      "--fleet",      "fleet-test",
      "--dds-config", config,
      "--robot-id",   "killed"};
  std::unique_ptr<BackgroundProcess> sim;
  {
    auto first_aggregator =
        std::make_unique<ServiceProcess>(aggregator_args(db, config), dir + "/aggregator1.log");
    ASSERT_FALSE(first_aggregator->address().empty()) << first_aggregator->log();
    AgentProcess agent(agent_args, dir + "/agent1.log");
    agent_args.insert(agent_args.end(),
                      {"--fri-listen", "127.0.0.1:" + std::to_string(agent.fri_port())});
    // A second per unanswered measurement: the link holds while the agent restarts.
    std::vector<std::string> args =
        testing::sim_args(agent.fri_port(), 4, 0.03, 0, 0, dir + "/sim");
    args.insert(args.end(), {"--answer-timeout", "1"});
    sim = std::make_unique<BackgroundProcess>(args, dir + "/sim.log");
    // kill -9 the agent in the middle of its second trial, once the aggregator has stored (and
    // acknowledged) the first outcome...
    ASSERT_TRUE(eventually(
        [&] {
          return agent.find_in_log("/2: started at").has_value() &&
                 !testing::read_file(journal + ".acked").empty();
        },
        60s, "the second trial under way and the first outcome acknowledged"))
        << agent.log();
    agent.kill_now();
    // ...and then the aggregator.
    ASSERT_EQ(stats_trials(first_aggregator->address()), 1u) << first_aggregator->log();
    first_aggregator->kill_now();
  }
  const Journalled before = journalled({journal});
  ASSERT_EQ(before.begins, 2);
  ASSERT_EQ(before.outcomes.size(), 1u);

  ServiceProcess aggregator(aggregator_args(db, config), dir + "/aggregator2.log");
  ASSERT_FALSE(aggregator.address().empty()) << aggregator.log();
  AgentProcess agent(agent_args, dir + "/agent2.log");
  EXPECT_EQ(agent.wait(), 0) << agent.log();
  EXPECT_EQ(sim->wait(), 0) << sim->log();
  const Journalled after = journalled({journal});
  ASSERT_EQ(after.outcomes.size(), 4u);  // trial 2 recorded as interrupted
  const auto stored = await_stored(aggregator.address(), after.outcomes.size());
  EXPECT_EQ(stored, after.outcomes) << aggregator.log();
  EXPECT_EQ(stats_trials(aggregator.address()), 4u);
  // The live table: the agent's state arrived while it ran.
  const auto heard = robots(aggregator.address());
  ASSERT_EQ(heard.size(), 1u);
  EXPECT_EQ(heard[0].robot_id(), "killed");
  EXPECT_GT(heard[0].states_received(), 0u);
  EXPECT_EQ(heard[0].pose_size(), 4);
}

}  // namespace
}  // namespace seek
