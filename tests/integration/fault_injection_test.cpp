// Faults on the FRI link between seek-sim and seek-agent, as processes on loopback: each
// injected fault (services/sim/fault_injection.h) has its expected outcome - bridged, graded
// down, or a safe stop journalled with the controller's reason - and under every one of them
// the robot never receives a jump, a NaN or a command out of limits (the controller would have
// refused it and said so in the truth), nor moves faster than the program's moves allow.

#include <gmock/gmock.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "seek/v1/campaign.pb.h"
#include "services/records/journal.h"
#include "services/records/witnesses.h"
#include "tests/support/background_process.h"
#include "tests/support/process.h"

namespace seek {
namespace {

using testing::read_file;

enum class Expected { kNoEffect, kBridged, kGradedDown, kSafeStop };

struct FaultCase {
  const char* name;
  const char* fault;
  Expected expected;
  int trials = 1;
  bool remote_drops = false;  // the agent must drop some measurements (and count them)
};

void PrintTo(const FaultCase& c, std::ostream* out) { *out << c.fault; }

std::vector<v1::TrialTruth> read_truth(const std::string& path) {
  std::vector<v1::TrialTruth> truth;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    v1::TrialTruth t;
    EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(line, &t).ok()) << line;
    truth.push_back(t);
  }
  return truth;
}

class FaultInjection : public ::testing::TestWithParam<FaultCase> {};

TEST_P(FaultInjection, HasItsExpectedOutcomeAndTheRobotNeverReceivesABadCommand) {
  const FaultCase& c = GetParam();
  const std::string dir = testing::scratch_directory(std::string("FaultInjection.") + c.name);
  testing::AgentProcess agent(
      {"--skill", std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/skills/example_skill.json",
       "--journal", dir + "/journal.jsonl", "--samples", "100", "--max-continuations", "0",
       "--fri-spin", "200"},
      dir + "/agent.log");
  std::vector<std::string> sim =
      testing::sim_args(agent.fri_port(), c.trials, 0.0, 0.004, 0.002, dir + "/sim");
  // Lockstep, and the simulator waits for no answer to a measurement it lost or damaged, so
  // only the injected faults cost answers. A generous answer timeout keeps this machine's own
  // stalls (a loaded ctest run) from adding losses of their own.
  sim.insert(sim.end(), {"--fault", c.fault, "--answer-timeout", "0.05", "-q"});
  testing::BackgroundProcess simulator(sim, dir + "/sim.log");
  EXPECT_EQ(agent.wait(), 0) << read_file(dir + "/agent.log");
  EXPECT_EQ(simulator.wait(), 0) << read_file(dir + "/sim.log");

  const std::vector<v1::TrialTruth> truth = read_truth(dir + "/sim/truth.jsonl");
  std::vector<v1::TrialRecord> outcomes;
  for (const v1::JournalEntry& e : records::read_journal(dir + "/journal.jsonl"))
    if (e.has_outcome()) outcomes.push_back(e.outcome());
  ASSERT_EQ(truth.size(), static_cast<std::size_t>(c.trials)) << read_file(dir + "/sim.log");
  ASSERT_EQ(outcomes.size(), truth.size()) << read_file(dir + "/agent.log");

  std::uint64_t injected = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const v1::TrialTruth& t = truth[i];
    const v1::TrialRecord& r = outcomes[i];
    injected += t.link().faults_injected();
    EXPECT_EQ(t.link().injected(), c.fault);
    // Nothing the controller had to refuse, and no motion faster than its moves (250 mm/s).
    for (const char* refused : {"jump", "limits", "interpolation", "cmdFlags"})
      EXPECT_THAT(t.controller_fault(), ::testing::Not(::testing::HasSubstr(refused)));
    EXPECT_LT(t.link().max_measured_step(), 0.25 * 0.001 * 1.2) << "trial " << t.trial();
    // The two witnesses agree: the truth records what the agent concluded (seekctl verify).
    EXPECT_EQ(t.agent_outcome(), r.outcome()) << "trial " << t.trial();
    // Both low-pass the same force, the agent without the measurements the link lost: the
    // peaks agree as seekctl verify asks.
    EXPECT_NEAR(r.max_force(), t.max_force(), records::peak_force_tolerance(r, t, 0.5))
        << "trial " << t.trial() << ", " << r.timing().missed() << " measurements missed";
    const bool link_fault = t.reason() == "link fault";
    if (c.expected == Expected::kSafeStop && i == 0) {
      EXPECT_TRUE(link_fault) << t.reason();
      EXPECT_EQ(r.outcome(), "link quality");
      // The journal names the controller's reason.
      EXPECT_THAT(r.controller_error(), ::testing::HasSubstr("answers lost")) << r.outcome();
      EXPECT_EQ(r.controller_error(), t.controller_fault());
    } else {
      EXPECT_FALSE(link_fault) << "trial " << t.trial() << ": " << t.controller_fault();
      EXPECT_NE(r.outcome(), "link quality");
      EXPECT_EQ(r.controller_error(), "");
    }
    if (c.expected == Expected::kGradedDown && i == 0) {
      EXPECT_THAT(t.link().worst_quality(), ::testing::AnyOf("ok", "bad"));
    }
  }
  EXPECT_GT(injected, 0u) << "the fault never acted";
  std::uint64_t remote_dropped = 0;
  for (const v1::TrialRecord& r : outcomes)
    remote_dropped += r.timing().dropped() + r.timing().stale();
  if (c.remote_drops) {
    EXPECT_GT(remote_dropped, 0u) << "the agent counted what it dropped";
  }
  std::uint64_t bridged = 0;
  for (const v1::TrialTruth& t : truth) bridged += t.link().answers_bridged();
  if (c.expected == Expected::kBridged) {
    EXPECT_GT(bridged, 0u) << "a lost answer was bridged";
  }
  if (c.expected == Expected::kNoEffect) {
    EXPECT_EQ(bridged, 0u) << bridged << " answers missed for " << injected << " faults";
  }
}

// Measurements lost, duplicated, reordered or damaged on their way to the remote; answers
// delayed, silenced, or arriving with a wrong id or size.
INSTANTIATE_TEST_SUITE_P(
    EachFault, FaultInjection,
    ::testing::Values(FaultCase{"Loss", "loss:p=0.01", Expected::kBridged},
                      FaultCase{"ShortBurst", "burst:length=10,every=0.3", Expected::kGradedDown},
                      FaultCase{"LongBurst", "burst:length=30,every=0.3", Expected::kSafeStop},
                      FaultCase{"Delay", "delay:mean=0.0003,jitter=0.0001", Expected::kGradedDown},
                      FaultCase{"Duplicate", "duplicate:p=0.05", Expected::kNoEffect},
                      FaultCase{"Reorder", "reorder:p=0.02", Expected::kBridged},
                      FaultCase{"Corrupt", "corrupt:p=0.02", Expected::kBridged, 1, true},
                      FaultCase{"Silence", "silence:at=0.3,for=0.3", Expected::kSafeStop, 2},
                      FaultCase{"WrongId", "wrong-id:p=0.02", Expected::kBridged},
                      FaultCase{"WrongSize", "wrong-size:p=0.02", Expected::kBridged}),
    [](const ::testing::TestParamInfo<FaultCase>& param) { return param.param.name; });

}  // namespace
}  // namespace seek
