// Signed skills over the real parts: a seek-aggregator of a secure fleet (PKI from
// deploy/pki/seek-pki) signs each version its registry serves, seekctl checks a file as a robot
// would, and a seek-agent of the fleet runs only what verifies: it refuses an unsigned skill at
// start, and a version signed after the registry's certificate was revoked while it runs,
// journalling the refusal and keeping the version it had.

#include <gmock/gmock.h>
#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "seek/v1/aggregator.grpc.pb.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/refine_convert.h"
#include "services/records/journal.h"
#include "tests/support/background_process.h"
#include "tests/support/dds_config.h"
#include "tests/support/eventually.h"
#include "tests/support/fleet_pki.h"
#include "tests/support/process.h"

namespace seek {
namespace {

using namespace std::chrono_literals;
using testing::AgentProcess;
using testing::BackgroundProcess;
using testing::eventually;
using ::testing::HasSubstr;
using testing::run_process;
using testing::ServiceProcess;

constexpr const char* kFleet = "signed-skills-test";

class SignedSkills : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::scratch_directory(
        "SignedSkills." +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    pki_ = dir_ + "/pki";
    config_ = testing::dds_test_config();
    testing::seek_pki("init", pki_, {"--fleet", kFleet});
    testing::seek_pki("aggregator", pki_, {"registry"});
    testing::seek_pki("robot", pki_, {"robot-1"});
    aggregator_ = std::make_unique<ServiceProcess>(
        std::vector<std::string>{testing::binary("seek-aggregator"), "--listen", "127.0.0.1:0",
                                 "--metrics", "off", "--db", dir_ + "/fleet.db", "--fleet", kFleet,
                                 "--dds-config", config_, "--fleet-credentials",
                                 pki_ + "/members/registry"},
        dir_ + "/aggregator.log");
    ASSERT_FALSE(aggregator_->address().empty()) << aggregator_->log();
    convert::from_json(testing::read_file(std::string(SEEK_SOURCE_DIR) +
                                          "/tests/fixtures/skills/example_skill.json"),
                       "example_skill.json", &first_);
  }

  std::uint32_t publish(const v1::Skill& skill, const std::string& family) const {
    auto stub = v1::Aggregator::NewStub(
        grpc::CreateChannel(aggregator_->address(), grpc::InsecureChannelCredentials()));
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + 5s);
    v1::PublishSkillRequest request;
    *request.mutable_skill() = skill;
    request.set_family(family);
    v1::SkillVersion reply;
    const grpc::Status status = stub->PublishSkill(&context, request, &reply);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return reply.version();
  }
  std::vector<std::string> robot_flags() const {
    return {"--robot-id",
            "robot-1",
            "--fleet",
            kFleet,
            "--dds-config",
            config_,
            "--fleet-credentials",
            pki_ + "/members/robot-1",
            "--ack-wait",
            "0"};
  }
  testing::ProcessResult seekctl(std::vector<std::string> args) const {
    args.insert(args.begin(), testing::binary("seekctl"));
    return run_process(args);
  }

  std::string dir_, pki_, config_;
  std::unique_ptr<ServiceProcess> aggregator_;
  v1::Skill first_;
};

TEST_F(SignedSkills, TheRegistryServesSignedVersionsAndSeekctlTellsWhichFilesTheFleetIssued) {
  ASSERT_EQ(publish(first_, "peg"), 1u);
  const std::string issued = dir_ + "/issued.json";
  const auto got = seekctl(
      {"skills", "get", "--family", "peg", "--server", aggregator_->address(), "-o", issued});
  ASSERT_EQ(got.exit_code, 0) << got.err;
  const std::string robot = pki_ + "/members/robot-1";
  auto verified = seekctl({"skills", "verify", issued, "--fleet-credentials", robot});
  EXPECT_EQ(verified.exit_code, 0) << verified.err;
  EXPECT_THAT(verified.out, HasSubstr("version 1 of family peg, issued by registry"));
  EXPECT_EQ(
      seekctl({"skills", "verify", issued, "--fleet-credentials", robot, "--family", "socket"})
          .exit_code,
      2);

  // Passed off as a later version: the text edited, the signature left as it was.
  const std::string edited = dir_ + "/edited.json";
  std::ofstream(edited) << std::regex_replace(testing::read_file(issued),
                                              std::regex("\"version\": 1\\b"), "\"version\": 7");
  ASSERT_NE(testing::read_file(edited), testing::read_file(issued));
  verified = seekctl({"skills", "verify", edited, "--fleet-credentials", robot});
  EXPECT_EQ(verified.exit_code, 2);
  EXPECT_THAT(verified.err, HasSubstr("signature: tampered: "));

  const std::string unsigned_skill =
      std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/skills/example_skill.json";
  verified = seekctl({"skills", "verify", unsigned_skill, "--fleet-credentials", robot});
  EXPECT_EQ(verified.exit_code, 2);
  EXPECT_THAT(verified.err, HasSubstr("signature: unsigned: "));
}

TEST_F(SignedSkills, AnAgentOfTheFleetRefusesAtStartASkillNoRegistrySigned) {
  std::vector<std::string> args = {
      testing::binary("seek-agent"),
      "--skill",
      std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/skills/example_skill.json",
      "--fri-listen",
      "127.0.0.1:0",
      "--max-trials",
      "1"};
  for (const std::string& flag : robot_flags()) args.push_back(flag);
  const testing::ProcessResult refused = run_process(args);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_THAT(refused.err, HasSubstr("example_skill.json: signature: unsigned: "));
}

// The registry's certificate is revoked while the robot runs version 1: version 2, served after,
// carries a revoked signer's signature, so the robot keeps version 1 and says why in each record.
TEST_F(SignedSkills, AVersionSignedByARevokedRegistryIsRefusedAndTheRefusalJournalled) {
  ASSERT_EQ(publish(first_, "peg"), 1u);
  v1::RefineRequest refine;
  *refine.mutable_skill() = first_;
  refine.mutable_options()->set_family("peg");
  v1::TrialRecord* found = refine.add_outcomes();
  found->set_success(true);
  found->add_found_position(0.002);
  found->add_found_position(0.0);
  const v1::Skill second = convert::refine(refine);

  const std::string journal = dir_ + "/journal.jsonl";
  std::vector<std::string> args = {
      "--skill-family",      "peg",   "--skill-registry", aggregator_->address(),
      "--journal",           journal, "--samples",        "100",
      "--max-continuations", "0"};
  for (const std::string& flag : robot_flags()) args.push_back(flag);
  AgentProcess agent(args, dir_ + "/agent.log");
  BackgroundProcess sim(testing::sim_args(agent.fri_port(), 4, 0.0, 0.003, 0.002, dir_ + "/sim"),
                        dir_ + "/sim.log");
  ASSERT_TRUE(eventually(
      [&] {
        if (!std::filesystem::exists(journal)) return false;
        for (const v1::JournalEntry& e : records::read_journal(journal))
          if (e.has_outcome()) return true;
        return false;
      },
      60s, "the first trial's outcome"));
  testing::seek_pki("revoke", pki_, {"registry"});  // robot-1's crl.pem now lists it
  EXPECT_EQ(publish(second, ""), 2u);
  EXPECT_EQ(agent.wait(), 0) << testing::read_file(dir_ + "/agent.log");
  EXPECT_EQ(sim.wait(), 0);

  int records = 0, refusals = 0;
  for (const v1::JournalEntry& e : records::read_journal(journal)) {
    if (!e.has_outcome()) continue;
    ++records;
    EXPECT_EQ(e.outcome().skill_id(), first_.id()) << "ran a version signed after revocation";
    for (const v1::SkillRefusal& r : e.outcome().skill_refusals()) {
      ++refusals;
      EXPECT_EQ(r.family(), "peg");
      EXPECT_EQ(r.version(), 2u);
      EXPECT_EQ(r.skill_id(), second.id());
      EXPECT_THAT(r.reason(), HasSubstr("signature: revoked signer: registry"));
    }
  }
  EXPECT_EQ(records, 4);
  EXPECT_GE(refusals, 1) << testing::read_file(dir_ + "/agent.log");
}

}  // namespace
}  // namespace seek
