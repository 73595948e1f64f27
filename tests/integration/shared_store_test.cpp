// Two seek-aggregator processes on one real PostgreSQL server, both subscribed to the same
// fleet of simulated agents (fleet_load, real Cyclone DDS on loopback). One is killed with
// SIGKILL mid-campaign: every journalled outcome is stored exactly once and every agent still
// gets its acknowledgements, from the survivor. Then the server itself goes away: the
// aggregator reports NOT_SERVING, acknowledges nothing, and catches up once it is back.
// Last, a replicated store (Patroni, a primary and its synchronous standby) loses its primary
// mid-campaign: the standby is promoted, the aggregators follow their multi-host URI to it,
// and every journalled outcome is on the new primary exactly once.

#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>
#include <thread>

#include "seek/v1/aggregator.grpc.pb.h"
#include "tests/support/aggregator_client.h"
#include "tests/support/background_process.h"
#include "tests/support/dds_config.h"
#include "tests/support/eventually.h"
#include "tests/support/fleet_pki.h"
#include "tests/support/journalled.h"
#include "tests/support/patroni_cluster.h"
#include "tests/support/postgres_server.h"
#include "tests/support/process.h"

namespace seek {
namespace {

using namespace std::chrono_literals;
using testing::BackgroundProcess;
using testing::eventually;
using testing::ServiceProcess;

std::vector<std::string> aggregator_args(const std::string& db, const std::string& id,
                                         const std::string& config) {
  return {testing::binary("seek-aggregator"),
          "--listen",
          "127.0.0.1:0",
          "--metrics",
          "127.0.0.1:0",
          "--db",
          db,
          "--id",
          id,
          "--fleet",
          "shared-store-test",
          "--dds-config",
          config};
}

std::vector<std::string> load_args(const std::string& folder, int agents, double seconds,
                                   const std::string& config) {
  return {testing::binary("fleet_load"),
          "--agents",
          std::to_string(agents),
          "--seconds",
          std::to_string(seconds),
          "--outcome-period",
          "0.25",
          "--state-rate",
          "20",
          "--folder",
          folder,
          "--fleet",
          "shared-store-test",
          "--dds-config",
          config,
          "--ack-timeout",
          "40"};
}

bool healthy(const std::string& address) {
  // No --service: seekctl health asks about the whole server, whichever program it is.
  return testing::run_process(
             {testing::binary("seekctl"), "health", "--server", address, "--timeout", "2"})
             .exit_code == 0;
}

class SharedStore : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const auto why = testing::PostgresServer::unavailable()) GTEST_SKIP() << *why;
  }
};

TEST_F(SharedStore, KillingOneOfTwoAggregatorsLosesAndDuplicatesNothing) {
  const std::string dir = testing::scratch_directory("SharedStore.Kill");
  const std::string config = testing::dds_test_config();
  testing::PostgresServer postgres("shared_store");
  const std::string uri = postgres.create_database("fleet");
  auto first = std::make_unique<ServiceProcess>(aggregator_args(uri, "aggregator-a", config),
                                                dir + "/a.log");
  ServiceProcess second(aggregator_args(uri, "aggregator-b", config), dir + "/b.log");
  ASSERT_FALSE(first->address().empty()) << first->log();
  ASSERT_FALSE(second.address().empty()) << second.log();

  BackgroundProcess load(load_args(dir + "/agents", 8, 6, config), dir + "/load.log");
  // Mid-campaign: once the first has stored some outcomes.
  ASSERT_TRUE(eventually([&] { return testing::stored_trial_ids(first->address()).size() >= 40; },
                         30s, "40 outcomes stored"))
      << first->log();
  first->kill_now();
  const std::size_t at_kill = testing::stored_trial_ids(second.address()).size();

  // Every outcome acknowledged (fleet_load exits 1 otherwise): after the kill, by the second.
  EXPECT_EQ(load.wait(), 0) << load.log();
  const std::multiset<std::string> expected = testing::journalled_trial_ids(dir + "/agents");
  ASSERT_GT(expected.size(), at_kill + 40) << "outcomes were published after the kill";
  std::multiset<std::string> stored;
  EXPECT_TRUE(
      eventually([&] { return (stored = testing::stored_trial_ids(second.address())) == expected; },
                 20s, "every journalled outcome stored once"))
      << "stored " << stored.size() << ", journalled " << expected.size();
  std::cout << "outcomes: " << expected.size() << " journalled, " << at_kill
            << " stored when the first aggregator was killed, " << stored.size()
            << " stored in the end\n";
  // Outcomes the survivor stored for the first time count under its own metric.
  const auto metrics =
      testing::run_process({"/usr/bin/curl", "-s", "http://" + second.metrics() + "/metrics"});
  EXPECT_NE(metrics.out.find("seek_trial_outcomes_total{"), std::string::npos) << metrics.out;
  EXPECT_NE(metrics.out.find("outcome=\"plan exhausted\""), std::string::npos);
}

TEST_F(SharedStore, AnUnreachableServerIsNotServingAndAcknowledgesNothingUntilItIsBack) {
  const std::string dir = testing::scratch_directory("SharedStore.Outage");
  const std::string config = testing::dds_test_config();
  testing::PostgresServer postgres("outage");
  const std::string uri = postgres.create_database("fleet");
  ServiceProcess aggregator(aggregator_args(uri, "aggregator", config), dir + "/aggregator.log");
  ASSERT_TRUE(healthy(aggregator.address()));

  postgres.stop();
  EXPECT_TRUE(eventually([&] { return !healthy(aggregator.address()); }, 10s, "NOT_SERVING"))
      << aggregator.log();
  BackgroundProcess load(load_args(dir + "/agents", 2, 2, config), dir + "/load.log");
  // Published while the server is down (the agents journal each outcome before publishing
  // it): most of the 16 journalled, none acknowledged.
  const auto journalled = [&] {
    return std::filesystem::exists(dir + "/agents") &&
           testing::journalled_trial_ids(dir + "/agents").size() >= 12;
  };
  ASSERT_TRUE(eventually(journalled, 20s, "12 outcomes journalled while the server is down"))
      << load.log();
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/agents")) {
    if (entry.path().extension() == ".acked") {
      EXPECT_EQ(testing::read_file(entry.path().string()), "") << entry.path();
    }
  }
  postgres.start();
  EXPECT_TRUE(eventually([&] { return healthy(aggregator.address()); }, 15s, "SERVING again"))
      << aggregator.log();
  EXPECT_EQ(load.wait(), 0) << load.log();  // every outcome acknowledged once stored
  EXPECT_EQ(testing::stored_trial_ids(aggregator.address()),
            testing::journalled_trial_ids(dir + "/agents"));
}

// The same kill in a secure fleet (deploy/pki/seek-pki credentials): each robot its own
// fleet_load process, since Cyclone holds one DDS identity per process.
TEST_F(SharedStore, InASecureFleetKillingOneOfTwoAggregatorsLosesAndDuplicatesNothing) {
  const std::string dir = testing::scratch_directory("SharedStore.SecureKill");
  const std::string config = testing::dds_test_config();
  const std::string pki = dir + "/pki";
  testing::seek_pki("init", pki, {"--fleet", "shared-store-test"});
  for (const char* name : {"aggregator-a", "aggregator-b"})
    testing::seek_pki("aggregator", pki, {name});
  testing::PostgresServer postgres("secure_store");
  const std::string uri = postgres.create_database("fleet");
  const auto secure_aggregator = [&](const std::string& id) {
    auto args = aggregator_args(uri, id, config);
    args.insert(args.end(), {"--fleet-credentials", pki + "/members/" + id});
    return args;
  };
  auto first = std::make_unique<ServiceProcess>(secure_aggregator("aggregator-a"), dir + "/a.log");
  ServiceProcess second(secure_aggregator("aggregator-b"), dir + "/b.log");
  ASSERT_FALSE(first->address().empty()) << first->log();
  ASSERT_FALSE(second.address().empty()) << second.log();

  std::vector<std::unique_ptr<BackgroundProcess>> robots;
  for (const std::string prefix : {"robot-a", "robot-b", "robot-c"}) {
    testing::seek_pki("robot", pki, {prefix + "0"});
    auto args = load_args(dir + "/" + prefix, 1, 6, config);
    args.insert(args.end(), {"--robot-prefix", prefix, "--members", pki + "/members"});
    robots.push_back(std::make_unique<BackgroundProcess>(args, dir + "/" + prefix + ".log"));
  }
  ASSERT_TRUE(eventually([&] { return testing::stored_trial_ids(first->address()).size() >= 20; },
                         30s, "20 outcomes stored"))
      << first->log();
  first->kill_now();
  const std::size_t at_kill = testing::stored_trial_ids(second.address()).size();

  std::multiset<std::string> expected;
  for (auto& robot : robots) EXPECT_EQ(robot->wait(), 0) << robot->log();
  for (const std::string prefix : {"robot-a", "robot-b", "robot-c"}) {
    const auto ids = testing::journalled_trial_ids(dir + "/" + prefix);
    expected.insert(ids.begin(), ids.end());
  }
  ASSERT_GT(expected.size(), at_kill + 10) << "outcomes were published after the kill";
  std::multiset<std::string> stored;
  EXPECT_TRUE(
      eventually([&] { return (stored = testing::stored_trial_ids(second.address())) == expected; },
                 20s, "every journalled outcome stored once"))
      << "stored " << stored.size() << ", journalled " << expected.size();
}

TEST_F(SharedStore, CheckingTheRollupsExitsByWhatItFound) {
  testing::PostgresServer postgres("check_rollups");
  const std::string uri = postgres.create_database("fleet");
  const auto check = [&](const std::string& db) {
    return testing::run_process(
        {testing::binary("seek-aggregator"), "--check-rollups", "--db", db});
  };
  const auto agreed = check(uri);  // migrates the new database, then checks it
  EXPECT_EQ(agreed.exit_code, 0) << agreed.err;
  EXPECT_NE(agreed.out.find("agree with its 0 trial(s)"), std::string::npos) << agreed.out;
  ASSERT_EQ(testing::run_process({"/usr/bin/psql", uri, "-qc",
                                  "INSERT INTO trial_hours VALUES ('r', 1, 's', 'tshix', 300, '', "
                                  "'', 1, 'success', 1, 472222, 1, 1, 30, 30, 0, 0)"})
                .exit_code,
            0);
  const auto rebuilt = check(uri);
  EXPECT_EQ(rebuilt.exit_code, 1) << rebuilt.err;
  EXPECT_NE(rebuilt.out.find("in 1 hour row(s) and 0 value row(s): rebuilt"), std::string::npos)
      << rebuilt.out;
  EXPECT_EQ(check(uri).exit_code, 0);
  const auto missing = check("/nonexistent/trials.db");
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.err.find("there is no store /nonexistent/trials.db"), std::string::npos)
      << missing.err;
  postgres.stop();
  const auto unreachable = check(uri);
  EXPECT_EQ(unreachable.exit_code, 3);
  EXPECT_NE(unreachable.err.find("hosts tried: 127.0.0.1:" + std::to_string(postgres.port())),
            std::string::npos)
      << unreachable.err;
}

TEST(ReplicatedStore, LosingThePrimaryMidCampaignLosesAndDuplicatesNothing) {
  if (const auto why = testing::PatroniCluster::unavailable()) GTEST_SKIP() << *why;
  const std::string dir = testing::scratch_directory("ReplicatedStore.Failover");
  const std::string config = testing::dds_test_config();
  testing::PatroniCluster cluster("seek-failover", 2);
  ASSERT_TRUE(eventually([&] { return cluster.replicating(); }, 90s,
                         "a primary and its synchronous standby", testing::PatroniCluster::kPoll))
      << cluster.log(0) << cluster.log(1);
  const int primary = cluster.leader();
  const int standby = 1 - primary;
  // Commits wait for the standby: it is named in synchronous_standby_names and streams in sync.
  // Patroni sets both moments after it reports the standby in sync: each is waited for.
  const auto settles = [&](int node, const std::string& sql, const std::string& expected) {
    std::string found;
    EXPECT_TRUE(
        eventually([&] { return (found = cluster.query(node, "postgres", sql)) == expected; }, 10s,
                   sql, testing::PatroniCluster::kPoll))
        << "found " << found << ", expected " << expected;
  };
  settles(primary, "SHOW synchronous_standby_names", "\"" + cluster.name(standby) + "\"\n");
  settles(primary, "SELECT application_name, sync_state FROM pg_stat_replication",
          cluster.name(standby) + "|sync\n");
  const std::string uri = cluster.create_database("fleet");
  // A synchronous commit waits for the standby to flush the database's creation, not to replay
  // it: it is there to connect to once replayed.
  settles(standby, "SELECT datname FROM pg_database WHERE datname = 'fleet'", "fleet\n");

  // A standby alone is no primary: a clear refusal naming it.
  const auto refused = testing::run_process(
      {testing::binary("seek-aggregator"), "--listen", "127.0.0.1:0", "--db",
       cluster.node_uri(standby, "fleet") + "?target_session_attrs=read-write"});
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.err.find("session is read-only"), std::string::npos) << refused.err;

  ServiceProcess a(aggregator_args(uri, "aggregator-a", config), dir + "/a.log");
  ServiceProcess b(aggregator_args(uri, "aggregator-b", config), dir + "/b.log");
  ASSERT_FALSE(a.address().empty()) << a.log();
  ASSERT_FALSE(b.address().empty()) << b.log();
  BackgroundProcess load(load_args(dir + "/agents", 8, 20, config), dir + "/load.log");
  ASSERT_TRUE(eventually([&] { return testing::stored_trial_ids(a.address()).size() >= 60; }, 30s,
                         "60 outcomes stored"))
      << a.log();

  const auto killed = std::chrono::steady_clock::now();
  cluster.kill_node(primary);
  // How long the aggregators were NOT_SERVING: from the kill until both serve again.
  ASSERT_TRUE(eventually([&] { return !healthy(a.address()); }, 10s, "NOT_SERVING", 100ms))
      << a.log();
  ASSERT_TRUE(eventually([&] { return healthy(a.address()) && healthy(b.address()); }, 60s,
                         "both aggregators SERVING on the new primary", 100ms))
      << a.log() << cluster.log(standby);
  const double not_serving =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  EXPECT_EQ(cluster.leader(), standby);

  EXPECT_EQ(load.wait(), 0) << load.log();  // every outcome acknowledged once stored
  const std::multiset<std::string> expected = testing::journalled_trial_ids(dir + "/agents");
  EXPECT_EQ(testing::stored_trial_ids(a.address()), expected);
  // On the new primary itself: every journalled outcome, each once.
  const std::string counted =
      cluster.query(standby, "fleet", "SELECT count(*), count(DISTINCT trial_id) FROM trials");
  EXPECT_EQ(counted,
            std::to_string(expected.size()) + "|" + std::to_string(expected.size()) + "\n");
  std::cout << "outcomes: " << expected.size() << " journalled, "
            << counted.substr(0, counted.find('|'))
            << " on the new primary; NOT_SERVING for at most " << not_serving
            << " s after the primary was killed\n";
}

}  // namespace
}  // namespace seek
