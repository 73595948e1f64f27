// seek-agent against seek-sim (and seek-planner) as processes on loopback: trials succeed and
// fail as they should, faults end trials safely, and the journal holds every trial exactly once
// across a kill -9.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "services/records/journal.h"
#include "tests/support/background_process.h"
#include "tests/support/eventually.h"
#include "tests/support/process.h"
#include "tests/support/tls_certificates.h"

namespace seek {
namespace {

using ::testing::HasSubstr;
using testing::read_file;

using Process = testing::BackgroundProcess;
using testing::AgentProcess;
using testing::eventually;
using testing::sim_args;
using namespace std::chrono_literals;

// A seek-planner on a port of the system's choosing.
std::unique_ptr<testing::ServiceProcess> start_planner(const std::string& log,
                                                       const std::string& listen = "127.0.0.1:0") {
  return std::make_unique<testing::ServiceProcess>(
      std::vector<std::string>{testing::binary("seek-planner"), "--listen", listen, "--metrics",
                               "off"},
      log);
}

std::string skill_file() {
  return std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/skills/example_skill.json";
}

struct Outcomes {
  std::map<std::string, int> count;  // trial id -> outcomes recorded
  std::vector<v1::TrialRecord> records;
  int begins = 0;
};

Outcomes read_outcomes(const std::string& journal) {
  Outcomes o;
  for (const v1::JournalEntry& e : records::read_journal(journal)) {
    if (e.has_begin()) ++o.begins;
    if (e.has_outcome()) {
      ++o.count[e.outcome().trial_id()];
      o.records.push_back(e.outcome());
    }
  }
  return o;
}

std::size_t outcome_count(const std::string& journal) {
  return read_outcomes(journal).records.size();
}

TEST(AgentProcess, PlannerSimAndAgentRunTrialsOnLoopback) {
  const std::string dir = testing::scratch_directory("AgentProcess.Trials");
  const auto planner = start_planner(dir + "/planner.log");
  AgentProcess agent({"--planner", planner->address(), "--skill", skill_file(), "--journal",
                      dir + "/journal.jsonl", "--samples", "200", "--trace", dir + "/traces",
                      "--keep-plans", dir + "/plans"},
                     dir + "/agent.log");
  Process sim(sim_args(agent.fri_port(), 3, 0.0, 0.004, 0.002, dir + "/sim"), dir + "/sim.log");
  EXPECT_EQ(agent.wait(), 0) << read_file(dir + "/agent.log");
  EXPECT_EQ(sim.wait(), 0);
  const Outcomes o = read_outcomes(dir + "/journal.jsonl");
  EXPECT_EQ(o.begins, 3);
  ASSERT_EQ(o.records.size(), 3u) << read_file(dir + "/agent.log");
  int successes = 0;
  for (const v1::TrialRecord& r : o.records) {
    successes += r.success();
    EXPECT_EQ(o.count.at(r.trial_id()), 1);
    EXPECT_EQ(r.planner(), "tshix");
    ASSERT_GE(r.plan_ids_size(), 1);
    // Every plan run is named, in order, and kept; every trial traced.
    EXPECT_EQ(r.plan_ids_size(), static_cast<int>(r.plans()));
    for (const std::string& id : r.plan_ids())
      EXPECT_TRUE(std::filesystem::exists(dir + "/plans/" + id + ".json")) << id;
    EXPECT_GT(r.plan_progress(), 0);
    std::string trace_name = r.trial_id();
    std::replace(trace_name.begin(), trace_name.end(), '/', '_');
    EXPECT_THAT(read_file(dir + "/traces/trace_" + trace_name + ".csv"), HasSubstr("setpoint_x"));
    EXPECT_GT(r.timing().cycles(), 100u);
    EXPECT_GT(r.timing().latency_p50_us(), 0);
  }
  EXPECT_GE(successes, 1) << read_file(dir + "/agent.log");
  EXPECT_THAT(read_file(dir + "/planner.log"), HasSubstr("method=PlanSearch status=OK"));
}

// The dry run over the real link, with the hole right under the starts: the plan runs in the
// air, so nothing seats; each trial ends as a dry run, was tared, and seekctl verify finds
// journal and truth agreeing.
TEST(AgentProcess, ADryRunRunsThePlanInTheAirAndNothingSeats) {
  const std::string dir = testing::scratch_directory("AgentProcess.DryRun");
  const std::string journal = dir + "/journal.jsonl";
  AgentProcess agent({"--skill", skill_file(), "--journal", journal, "--samples", "100",
                      "--dry-run", "--plan-figures", dir + "/figures"},
                     dir + "/agent.log");
  Process sim(sim_args(agent.fri_port(), 2, 0.0, 0.0, 0.001, dir + "/sim"), dir + "/sim.log");
  EXPECT_EQ(agent.wait(), 0) << read_file(dir + "/agent.log");
  EXPECT_EQ(sim.wait(), 0);
  const Outcomes o = read_outcomes(journal);
  ASSERT_EQ(o.records.size(), 2u) << read_file(dir + "/agent.log");
  for (const v1::TrialRecord& r : o.records) {
    EXPECT_EQ(r.outcome(), "dry run");
    EXPECT_FALSE(r.success());
    EXPECT_EQ(r.plans(), 1u);
    EXPECT_EQ(r.reflex_triggers(), 0u);
    EXPECT_EQ(r.tare_size(), 4);
    // Its plan drawn over the fixture frame before it ran, walked through the arm and passed.
    ASSERT_EQ(r.plan_ids_size(), 1);
    const std::string trial = r.trial_id().substr(r.trial_id().rfind('/') + 1);
    const std::string figure =
        read_file(dir + "/figures/trial-" + trial + "-plan-" + r.plan_ids(0) + ".svg");
    EXPECT_THAT(figure, HasSubstr("the plan over the fixture frame"));
    EXPECT_THAT(figure, HasSubstr("walked: "));
    EXPECT_THAT(figure, HasSubstr(">A7<"));
    EXPECT_FALSE(r.has_plan_refusal());
  }
  const testing::ProcessResult verified =
      testing::run_process({testing::binary("seekctl"), "verify", "--journal", journal, "--truth",
                            dir + "/sim/truth.jsonl"});
  EXPECT_EQ(verified.exit_code, 0) << verified.err;
}

// seek-agent asks an mTLS seek-planner for its plans: with its client certificate the trial
// runs on the planner's plans; without one the planner refuses it and no plan comes.
TEST(AgentProcess, TheAgentTalksMtlsToThePlanner) {
  const std::string dir = testing::scratch_directory("AgentProcess.Mtls");
  ASSERT_EQ(testing::make_tls_certificates(dir), "");
  testing::ServiceProcess planner(
      {testing::binary("seek-planner"), "--listen", "127.0.0.1:0", "--metrics", "off", "--tls-cert",
       dir + "/server.pem", "--tls-key", dir + "/server.key", "--tls-client-ca", dir + "/ca.pem"},
      dir + "/planner.log");
  AgentProcess agent(
      {"--planner", planner.address(), "--planner-tls-ca", dir + "/ca.pem", "--planner-tls-cert",
       dir + "/client.pem", "--planner-tls-key", dir + "/client.key", "--skill", skill_file(),
       "--journal", dir + "/journal.jsonl", "--samples", "200"},
      dir + "/agent.log");
  Process sim(sim_args(agent.fri_port(), 1, 0.0, 0.004, 0.0, dir + "/sim"), dir + "/sim.log");
  EXPECT_EQ(agent.wait(), 0) << read_file(dir + "/agent.log");
  sim.wait();
  const Outcomes o = read_outcomes(dir + "/journal.jsonl");
  ASSERT_EQ(o.records.size(), 1u) << read_file(dir + "/agent.log");
  EXPECT_GE(o.records[0].plan_ids_size(), 1);
  EXPECT_THAT(read_file(dir + "/planner.log"), HasSubstr("method=PlanSearch status=OK"));

  // A client certificate is required: TLS alone does not get a plan.
  AgentProcess refused(
      {"--planner", planner.address(), "--planner-tls-ca", dir + "/ca.pem", "--skill", skill_file(),
       "--journal", dir + "/refused.jsonl", "--samples", "200", "--max-trials", "1"},
      dir + "/refused.log");
  Process sim2(sim_args(refused.fri_port(), 1, 0.0, 0.004, 0.0, dir + "/sim2"), dir + "/sim2.log");
  EXPECT_TRUE(eventually([&] { return refused.find_in_log("planner unavailable").has_value(); },
                         30s, "the planner refusing a client without a certificate"))
      << read_file(dir + "/refused.log");
}

TEST(AgentProcess, AStartFarOutsideTheDistributionFails) {
  const std::string dir = testing::scratch_directory("AgentProcess.Far");
  AgentProcess agent(
      {"--skill", skill_file(), "--journal", dir + "/journal.jsonl", "--samples", "100"},
      dir + "/agent.log");
  Process sim(sim_args(agent.fri_port(), 1, 0.06, 0.0, 0.0, dir + "/sim"), dir + "/sim.log");
  EXPECT_EQ(agent.wait(), 0);
  sim.wait();
  const Outcomes o = read_outcomes(dir + "/journal.jsonl");
  ASSERT_EQ(o.records.size(), 1u);
  EXPECT_FALSE(o.records[0].success());
  EXPECT_THAT(read_file(dir + "/sim/truth.jsonl"), HasSubstr("\"inserted\":false"));
}

TEST(AgentProcess, ASilentSimulatorEndsTheTrial) {
  const std::string dir = testing::scratch_directory("AgentProcess.Silent");
  AgentProcess agent({"--skill", skill_file(), "--journal", dir + "/journal.jsonl", "--samples",
                      "300", "--max-trials", "1"},
                     dir + "/agent.log");
  Process sim(sim_args(agent.fri_port(), 3, 0.03, 0.0, 0.0, dir + "/sim"), dir + "/sim.log");
  // The controller vanishes once the trial runs its plan.
  ASSERT_TRUE(
      eventually([&] { return agent.find_in_log("started at") && agent.find_in_log(": plan "); },
                 20s, "the trial started and its plan"))
      << read_file(dir + "/agent.log");
  sim.kill_now();
  ASSERT_TRUE(eventually([&] { return outcome_count(dir + "/journal.jsonl") > 0; }, 10s,
                         "the trial's outcome journalled"))
      << read_file(dir + "/agent.log");
  const Outcomes o = read_outcomes(dir + "/journal.jsonl");
  ASSERT_EQ(o.records.size(), 1u) << read_file(dir + "/agent.log");
  EXPECT_EQ(o.records[0].outcome(), "link quality");
  agent.kill_now();
}

TEST(AgentProcess, TheJournalSurvivesAKillWithoutDuplicates) {
  const std::string dir = testing::scratch_directory("AgentProcess.Kill");
  // One plan per trial: the journal's story needs no continuations, and a sanitised build
  // reaches the second trial in a third of the time.
  std::vector<std::string> agent_args = {
      "--skill",   skill_file(), "--journal",           dir + "/journal.jsonl",
      "--samples", "300",        "--max-continuations", "0"};
  std::unique_ptr<Process> sim;
  int port = 0;
  {
    AgentProcess agent(agent_args, dir + "/agent1.log");
    port = agent.fri_port();
    // While nobody answers, the lockstep simulator waits a second per measurement, so the link
    // stays good for as long as the agent takes to restart (the KRC grades the last 100).
    std::vector<std::string> args = sim_args(port, 3, 0.03, 0.0, 0.0, dir + "/sim");
    args.insert(args.end(), {"--answer-timeout", "1"});
    sim = std::make_unique<Process>(args, dir + "/sim.log");
    // Kill it in the middle of the second trial.
    ASSERT_TRUE(eventually([&] { return agent.find_in_log("/2: started at").has_value(); }, 60s,
                           "the second trial under way"))
        << read_file(dir + "/agent1.log");
    agent.kill_now();
  }
  const Outcomes before = read_outcomes(dir + "/journal.jsonl");
  EXPECT_EQ(before.begins, 2);
  EXPECT_EQ(before.records.size(), 1u);
  agent_args.insert(agent_args.end(), {"--fri-listen", "127.0.0.1:" + std::to_string(port)});
  AgentProcess agent(agent_args, dir + "/agent2.log");
  EXPECT_EQ(agent.wait(), 0) << read_file(dir + "/agent2.log");
  EXPECT_EQ(sim->wait(), 0);
  const Outcomes after = read_outcomes(dir + "/journal.jsonl");
  ASSERT_EQ(after.records.size(), 3u) << read_file(dir + "/agent2.log");
  for (const auto& [id, n] : after.count) EXPECT_EQ(n, 1) << id;
  EXPECT_EQ(after.records[1].outcome(), "interrupted");
  EXPECT_THAT(read_file(dir + "/agent2.log"), HasSubstr("was interrupted by a restart"));
  // The restarted agent ended the orphaned trial on the controller too, not by its timeout.
  EXPECT_THAT(read_file(dir + "/sim/truth.jsonl"), HasSubstr("\"agent_outcome\":\"interrupted\""));
}

TEST(AgentProcess, AMissingPlannerMakesTheTrialWaitThenItRuns) {
  const std::string dir = testing::scratch_directory("AgentProcess.Backoff");
  // A port the system chose, then left free: the planner comes up there later.
  std::string planner_address = start_planner(dir + "/planner0.log")->address();
  AgentProcess agent({"--planner", planner_address, "--skill", skill_file(), "--journal",
                      dir + "/journal.jsonl", "--samples", "200"},
                     dir + "/agent.log");
  Process sim(sim_args(agent.fri_port(), 1, 0.0, 0.004, 0.0, dir + "/sim"), dir + "/sim.log");
  ASSERT_TRUE(eventually([&] { return agent.find_in_log("planner unavailable").has_value(); }, 20s,
                         "the agent to find the planner unavailable"))
      << read_file(dir + "/agent.log");
  const auto planner = start_planner(dir + "/planner.log", planner_address);
  EXPECT_EQ(agent.wait(), 0);
  sim.wait();
  const Outcomes o = read_outcomes(dir + "/journal.jsonl");
  ASSERT_EQ(o.records.size(), 1u);
  EXPECT_NE(o.records[0].outcome(), "planner unavailable");
}

// Two planner replicas: the agent's calls go to both in turn; when one is killed mid-campaign
// every later plan comes from the other, and no trial waits for the dead one or is given up.
TEST(AgentProcess, APlannerReplicaGoingAwayLeavesTheOtherServingEveryTrial) {
  const std::string dir = testing::scratch_directory("AgentProcess.Replicas");
  auto doomed = start_planner(dir + "/planner_a.log");
  const auto survivor = start_planner(dir + "/planner_b.log");
  AgentProcess agent(
      {"--planner", doomed->address() + "," + survivor->address(), "--skill", skill_file(),
       "--journal", dir + "/journal.jsonl", "--samples", "200", "--planner-patience", "20"},
      dir + "/agent.log");
  Process sim(sim_args(agent.fri_port(), 4, 0.0, 0.004, 0.002, dir + "/sim"), dir + "/sim.log");
  const auto planned_by = [&](const std::string& log) {
    const std::string text = read_file(log);
    std::size_t n = 0;
    for (auto at = text.find("method=PlanSearch status=OK"); at != std::string::npos;
         at = text.find("method=PlanSearch status=OK", at + 1))
      ++n;
    return n;
  };
  ASSERT_TRUE(eventually([&] { return outcome_count(dir + "/journal.jsonl") >= 2; }, 120s,
                         "two trials on both replicas"))
      << read_file(dir + "/agent.log");
  EXPECT_GE(planned_by(dir + "/planner_a.log"), 1u) << "round robin reaches the first replica";
  EXPECT_GE(planned_by(dir + "/planner_b.log"), 1u) << "round robin reaches the second replica";
  doomed->kill_now();
  const std::size_t before = planned_by(dir + "/planner_b.log");
  EXPECT_EQ(agent.wait(), 0) << read_file(dir + "/agent.log");
  sim.wait();
  const Outcomes o = read_outcomes(dir + "/journal.jsonl");
  ASSERT_EQ(o.records.size(), 4u);
  for (const v1::TrialRecord& r : o.records) {
    EXPECT_EQ(o.count.at(r.trial_id()), 1);
    EXPECT_NE(r.outcome(), "planner unavailable") << r.trial_id();
  }
  EXPECT_GT(planned_by(dir + "/planner_b.log"), before) << "the survivor plans the later trials";
}

// A replica that hangs (stopped: its connection stays open, nothing answers) costs one call its
// deadline; then it rests and the other replica serves the trials.
TEST(AgentProcess, AHungPlannerReplicaCostsOneDeadlineThenTheOtherServes) {
  const std::string dir = testing::scratch_directory("AgentProcess.HungReplica");
  const auto hung = start_planner(dir + "/planner_a.log");
  const auto live = start_planner(dir + "/planner_b.log");
  AgentProcess agent({"--planner", hung->address() + "," + live->address(), "--skill", skill_file(),
                      "--journal", dir + "/journal.jsonl", "--samples", "200", "--planner-timeout",
                      "1", "--planner-patience", "30"},
                     dir + "/agent.log");
  ::kill(hung->pid(), SIGSTOP);
  Process sim(sim_args(agent.fri_port(), 3, 0.0, 0.004, 0.002, dir + "/sim"), dir + "/sim.log");
  EXPECT_EQ(agent.wait(), 0) << read_file(dir + "/agent.log");
  sim.wait();
  ::kill(hung->pid(), SIGCONT);
  const Outcomes o = read_outcomes(dir + "/journal.jsonl");
  ASSERT_EQ(o.records.size(), 3u);
  for (const v1::TrialRecord& r : o.records) EXPECT_NE(r.outcome(), "planner unavailable");
  const std::string log = agent.log();
  std::size_t deadlines = 0;
  for (auto at = log.find("DEADLINE_EXCEEDED"); at != std::string::npos;
       at = log.find("DEADLINE_EXCEEDED", at + 1))
    ++deadlines;
  // Each rest (1, 2, 4, 8, 16, 30 s) ends with one more try of the hung replica: a handful over
  // the campaign, where round robin without rests would hang every other call.
  EXPECT_GE(deadlines, 1u) << log;
  EXPECT_LE(deadlines, 8u) << log;
}

// With --reuse-last-plan, a trial whose planner is gone runs the last first plan again instead
// of being given up; without it, the same outage gives the trial up.
TEST(AgentProcess, ReuseLastPlanRunsTheLastFirstPlanWhenNoPlannerAnswers) {
  const std::string dir = testing::scratch_directory("AgentProcess.ReuseLastPlan");
  auto planner = start_planner(dir + "/planner.log");
  AgentProcess agent({"--planner", planner->address(), "--skill", skill_file(), "--journal",
                      dir + "/journal.jsonl", "--samples", "200", "--planner-patience", "1",
                      "--planner-timeout", "0.5", "--reuse-last-plan"},
                     dir + "/agent.log");
  Process sim(sim_args(agent.fri_port(), 2, 0.0, 0.004, 0.002, dir + "/sim"), dir + "/sim.log");
  ASSERT_TRUE(eventually([&] { return agent.find_in_log("trial [0-9]+: plan ").has_value(); }, 60s,
                         "the first trial's plan"))
      << read_file(dir + "/agent.log");
  planner->kill_now();
  EXPECT_EQ(agent.wait(), 0) << read_file(dir + "/agent.log");
  sim.wait();
  const Outcomes o = read_outcomes(dir + "/journal.jsonl");
  ASSERT_EQ(o.records.size(), 2u) << read_file(dir + "/agent.log");
  EXPECT_THAT(agent.log(), HasSubstr("(reuse_last_plan)"));
  ASSERT_GE(o.records[0].plan_ids_size(), 1);
  ASSERT_GE(o.records[1].plan_ids_size(), 1);
  EXPECT_EQ(o.records[1].plan_ids(0), o.records[0].plan_ids(0));
  EXPECT_NE(o.records[1].outcome(), "planner unavailable");
}

TEST(AgentProcess, RecordingModeRecordsTheTeacherOverFri) {
  const std::string dir = testing::scratch_directory("AgentProcess.Record");
  AgentProcess agent({"--record", dir + "/demos", "--journal", dir + "/journal.jsonl"},
                     dir + "/agent.log");
  Process sim(
      {testing::binary("seek-sim"), "--remote", "127.0.0.1:" + std::to_string(agent.fri_port()),
       "--trials", "2", "--teach", "-o", dir + "/sim"},
      dir + "/sim.log");
  EXPECT_EQ(agent.wait(), 0) << read_file(dir + "/agent.log");
  sim.wait();
  const auto fit = testing::run_process(
      {testing::binary("seekctl"), "fit", dir + "/demos/robot-1_demo_001.csv",
       dir + "/demos/robot-1_demo_002.csv", "--wrench", "fx,fy", "-q", "-o", dir + "/skill.json"});
  EXPECT_EQ(fit.exit_code, 0) << fit.err;
}

}  // namespace
}  // namespace seek

namespace seek {
namespace {

// The same seeded lockstep campaign twice, the second while other processes load both cores:
// the truth files are byte for byte the same. No wall-clock time reaches simulated time: the
// arm rests still while the agent fetches its first plan, and each continuation is fetched
// while the plan before it runs, so the robot never holds, pressing, while the planner thinks.
TEST(AgentProcess, TheSameSeededLockstepCampaignGivesTheSameTruthHoweverBusyTheMachine) {
  const std::string dir = testing::scratch_directory("AgentProcess.Determinism");
  const auto planner = start_planner(dir + "/planner.log");
  auto campaign = [&](const std::string& name) {
    AgentProcess agent({"--planner", planner->address(), "--skill", skill_file(), "--journal",
                        dir + "/" + name + ".jsonl", "--samples", "100", "--seed", "5",
                        "--max-continuations", "2"},
                       dir + "/" + name + "-agent.log");
    std::vector<std::string> args =
        sim_args(agent.fri_port(), 3, 0.0, 0.004, 0.003, dir + "/" + name);
    args.insert(args.end(), {"--seed", "11", "--campaign-id", "4242", "--answer-timeout", "2"});
    Process sim(args, dir + "/" + name + "-sim.log");
    EXPECT_EQ(sim.wait(), 0) << read_file(dir + "/" + name + "-sim.log");
    EXPECT_EQ(agent.wait(), 0) << read_file(dir + "/" + name + "-agent.log");
    return read_file(dir + "/" + name + "/truth.jsonl");
  };
  const std::string quiet = campaign("quiet");
  std::vector<std::unique_ptr<Process>> load;
  for (int i = 0; i < 3; ++i) {
    load.push_back(std::make_unique<Process>(
        std::vector<std::string>{"/usr/bin/sha256sum", "/dev/zero"}, dir + "/load.log"));
  }
  const std::string busy = campaign("busy");
  load.clear();
  ASSERT_FALSE(quiet.empty());
  EXPECT_EQ(std::count(quiet.begin(), quiet.end(), '\n'), 3);
  EXPECT_EQ(quiet, busy);
  // The campaign did run continuations, so they are what the comparison covers.
  EXPECT_THAT(read_file(dir + "/quiet.jsonl"), HasSubstr("\"plans\":2"));
}

}  // namespace
}  // namespace seek
