// The fleet as processes on loopback: agents (real seek-agents against seek-sim, and
// fleet_load's simulated ones) publish over real Cyclone DDS to a seek-aggregator process with
// a real SQLite file. Whatever is killed, the aggregate holds each journalled outcome exactly once.

#include <gmock/gmock.h>
#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "seek/v1/aggregator.grpc.pb.h"
#include "seek/v1/campaign.pb.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/refine_convert.h"
#include "services/records/journal.h"
#include "tests/support/aggregator_client.h"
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
    for (const v1::JournalEntry& e : records::read_journal(path)) {
      if (e.has_outcome()) j.outcomes.insert(e.outcome().trial_id());
      if (e.has_begin()) ++j.begins;
    }
  }
  return j;
}

// What the aggregator holds once it holds `want` trials; fails the test after 20 s.
std::multiset<std::string> await_stored(const std::string& address, std::size_t want) {
  std::multiset<std::string> ids;
  EXPECT_TRUE(eventually([&] { return (ids = testing::stored_trial_ids(address)).size() >= want; },
                         20s, std::to_string(want) + " trials stored"));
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
  EXPECT_EQ(testing::stored_trial_ids(aggregator.address()), expected.outcomes);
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

v1::SkillVersion publish(const std::string& address, const v1::Skill& skill,
                         const std::string& family) {
  auto stub =
      v1::Aggregator::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 5s);
  v1::PublishSkillRequest request;
  *request.mutable_skill() = skill;
  request.set_family(family);
  v1::SkillVersion reply;
  const grpc::Status status = stub->PublishSkill(&context, request, &reply);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return reply;
}

// An agent that follows a skill family takes up the version published while it runs, from its
// next trial on and never within one; successes record where the hole was, which agrees with
// the simulator's truth.
TEST(FleetProcess, AnAgentTakesUpANewSkillVersionBetweenTrials) {
  const std::string dir = testing::scratch_directory("FleetProcess.SkillVersions");
  const std::string config = testing::dds_test_config();
  ServiceProcess aggregator(aggregator_args(dir + "/fleet.db", config), dir + "/aggregator.log");
  v1::Skill first;
  convert::from_json(testing::read_file(std::string(SEEK_SOURCE_DIR) +
                                        "/tests/fixtures/skills/example_skill.json"),
                     "example_skill.json", &first);
  EXPECT_EQ(publish(aggregator.address(), first, "peg").version(), 1u);
  // The next version, refined with one found position 2 mm east of the start.
  v1::RefineRequest refine;
  *refine.mutable_skill() = first;
  refine.mutable_options()->set_family("peg");
  v1::TrialRecord* found = refine.add_outcomes();
  found->set_success(true);
  found->add_found_position(0.002);
  found->add_found_position(0.0);
  const v1::Skill second = convert::refine(refine);
  ASSERT_NE(second.id(), first.id());

  const std::string journal = dir + "/journal.jsonl";
  AgentProcess agent({"--skill-family", "peg", "--skill-registry", aggregator.address(),
                      "--journal", journal, "--samples", "100", "--max-continuations", "0"},
                     dir + "/agent.log");
  BackgroundProcess sim(testing::sim_args(agent.fri_port(), 4, 0.0, 0.003, 0.002, dir + "/sim"),
                        dir + "/sim.log");
  ASSERT_TRUE(eventually(
      [&] {
        return std::filesystem::exists(journal) && journalled({journal}).outcomes.size() >= 1;
      },
      60s, "the first trial's outcome"));
  EXPECT_EQ(publish(aggregator.address(), second, "").version(), 2u);  // the lineage names it
  EXPECT_EQ(agent.wait(), 0) << testing::read_file(dir + "/agent.log");
  EXPECT_EQ(sim.wait(), 0);

  std::vector<v1::TrialRecord> records;
  for (const v1::JournalEntry& e : records::read_journal(journal)) {
    if (e.has_outcome()) records.push_back(e.outcome());
  }
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records.front().skill_id(), first.id());
  EXPECT_EQ(records.back().skill_id(), second.id());
  bool switched = false;
  for (const v1::TrialRecord& r : records) {
    EXPECT_EQ(r.skill_family(), "peg");
    EXPECT_TRUE(r.skill_id() == first.id() || r.skill_id() == second.id()) << r.skill_id();
    EXPECT_FALSE(switched && r.skill_id() == first.id()) << "went back to the first version";
    switched = switched || r.skill_id() == second.id();
  }
  EXPECT_THAT(testing::read_file(dir + "/agent.log"),
              ::testing::HasSubstr("skill family peg: now"));

  // Where the hole was: the seated pose relative to the start is minus the start's offset from
  // the hole, as the simulator knows it (the peg seats within its clearance of the axis).
  std::map<std::uint32_t, v1::TrialTruth> truth;
  std::istringstream lines(testing::read_file(dir + "/sim/truth.jsonl"));
  for (std::string line; std::getline(lines, line);) {
    v1::TrialTruth t;
    convert::from_json(line, "truth.jsonl", &t);
    truth[t.trial()] = t;
  }
  int found_positions = 0;
  for (const v1::TrialRecord& r : records) {
    EXPECT_GT(r.plan_progress(), 0);
    if (!r.success()) {
      EXPECT_EQ(r.found_position_size(), 0);
      continue;
    }
    ++found_positions;
    ASSERT_EQ(r.found_position_size(), 2);
    const v1::TrialTruth& t = truth.at(r.trial());
    EXPECT_NEAR(r.found_position(0), -t.start_offset(0), 0.5e-3);
    EXPECT_NEAR(r.found_position(1), -t.start_offset(1), 0.5e-3);
  }
  EXPECT_GE(found_positions, 1);
}

// A real agent's misses are evidence the refinement can use: each trial that ran its plan out
// (the hole 60 mm from every start, beyond the skill's reach) is regenerated from its version,
// options and seed to the very plan the agent ran (refine refuses a plan id that differs), and
// the misses widen the family's belief.
TEST(FleetProcess, ARealAgentsMissesAreRegeneratedToThePlansItRan) {
  const std::string dir = testing::scratch_directory("FleetProcess.Misses");
  const std::string skill_file =
      std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/skills/example_skill.json";
  v1::Skill skill;
  convert::from_json(testing::read_file(skill_file), "example_skill.json", &skill);
  const std::string journal = dir + "/journal.jsonl";
  AgentProcess agent(
      {"--skill", skill_file, "--journal", journal, "--samples", "60", "--max-continuations", "0"},
      dir + "/agent.log");
  BackgroundProcess sim(testing::sim_args(agent.fri_port(), 2, 0.06, 0.0, 0.0, dir + "/sim"),
                        dir + "/sim.log");
  EXPECT_EQ(agent.wait(), 0) << testing::read_file(dir + "/agent.log");
  EXPECT_EQ(sim.wait(), 0) << testing::read_file(dir + "/sim.log");

  v1::RefineRequest request;
  *request.mutable_skill() = skill;
  for (const v1::JournalEntry& e : records::read_journal(journal)) {
    if (e.has_outcome()) *request.add_outcomes() = e.outcome();
  }
  ASSERT_EQ(request.outcomes_size(), 2);
  for (const v1::TrialRecord& r : request.outcomes()) ASSERT_EQ(r.outcome(), "plan exhausted");
  const std::string catch_map = std::string(SEEK_SOURCE_DIR) + "/docs/figures/catch-map.csv";
  *request.mutable_options()->mutable_detection() =
      convert::to_proto(plan::DetectionModel::from_catch_map(testing::read_file(catch_map),
                                                             catch_map, 10, 300, true));
  const v1::Skill refined = convert::refine(request);
  EXPECT_EQ(refined.lineage().evidence().misses(), 2u);
  EXPECT_EQ(refined.lineage().evidence().found_positions(), 0u);
  v1::RefineRequest without = request;
  without.mutable_options()->clear_detection();
  const v1::Skill found_only = convert::refine(without);
  EXPECT_NE(refined.id(), found_only.id());
}

}  // namespace
}  // namespace seek
