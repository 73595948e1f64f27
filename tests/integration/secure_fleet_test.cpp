// A secure fleet on real Cyclone DDS Security over loopback: a seek-aggregator with aggregator
// credentials from deploy/pki/seek-pki, and robots (fleet_load processes, one identity each) with
// good, expired, revoked, borrowed and forged credentials, or none. Each test asserts what the
// store holds afterwards.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "tests/support/aggregator_client.h"
#include "tests/support/background_process.h"
#include "tests/support/dds_config.h"
#include "tests/support/eventually.h"
#include "tests/support/fleet_pki.h"
#include "tests/support/journalled.h"
#include "tests/support/process.h"

namespace seek {
namespace {

using namespace std::chrono_literals;
using testing::BackgroundProcess;
using testing::eventually;
using testing::run_process;
using testing::ServiceProcess;

constexpr const char* kFleet = "secure-fleet-test";

std::multiset<std::string> with_prefix(const std::multiset<std::string>& ids,
                                       const std::string& p) {
  std::multiset<std::string> out;
  for (const std::string& id : ids) {
    if (id.rfind(p, 0) == 0) out.insert(id);
  }
  return out;
}

class SecureFleet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test in its own process, in parallel: one folder per process.
    dir_ = testing::scratch_directory("SecureFleet." + std::to_string(getpid()));
    pki_ = dir_ + "/pki";
    config_ = testing::dds_test_config();
    testing::seek_pki("init", pki_, {"--fleet", kFleet});
    testing::seek_pki("aggregator", pki_, {"aggregator"});
    for (const char* robot : {"robot-0", "borrower-0", "forger-0", "revoked-0"})
      testing::seek_pki("robot", pki_, {robot});
    testing::seek_pki(
        "robot", pki_,
        {"expired-0", "--valid-from", "20200101000000Z", "--valid-until", "20200102000000Z"});
    // The revoked robot keeps the CRL it was given before its revocation, as a stolen
    // robot would: it still joins locally, and the fleet must refuse it.
    const std::string stale_crl = dir_ + "/stale-crl.pem";
    std::filesystem::copy_file(pki_ + "/members/revoked-0/crl.pem", stale_crl);
    testing::seek_pki("revoke", pki_, {"revoked-0"});
    std::filesystem::copy_file(stale_crl, pki_ + "/members/revoked-0/crl.pem",
                               std::filesystem::copy_options::overwrite_existing);
    aggregator_ = new ServiceProcess(
        {testing::binary("seek-aggregator"), "--listen", "127.0.0.1:0", "--metrics", "127.0.0.1:0",
         "--db", dir_ + "/trials.db", "--fleet", kFleet, "--dds-config", config_,
         "--fleet-credentials", pki_ + "/members/aggregator"},
        dir_ + "/aggregator.log");
  }
  static void TearDownTestSuite() {
    delete aggregator_;
    aggregator_ = nullptr;
  }
  void SetUp() override { ASSERT_FALSE(aggregator_->address().empty()) << aggregator_->log(); }

  // fleet_load as one robot (prefix "robot-" is robot-0), publishing for `seconds`.
  static std::vector<std::string> robot(const std::string& prefix, const std::string& folder,
                                        double seconds, double ack_timeout,
                                        std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {testing::binary("fleet_load"),
                                     "--agents",
                                     "1",
                                     "--robot-prefix",
                                     prefix,
                                     "--seconds",
                                     std::to_string(seconds),
                                     "--outcome-period",
                                     "0.25",
                                     "--state-rate",
                                     "20",
                                     "--ack-timeout",
                                     std::to_string(ack_timeout),
                                     "--folder",
                                     dir_ + "/" + folder,
                                     "--fleet",
                                     kFleet,
                                     "--dds-config",
                                     config_};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  static std::vector<std::string> secure(const std::string& prefix, const std::string& folder,
                                         double seconds, double ack_timeout,
                                         std::vector<std::string> extra = {}) {
    extra.insert(extra.begin(), {"--members", pki_ + "/members"});
    return robot(prefix, folder, seconds, ack_timeout, extra);
  }
  static std::multiset<std::string> stored() {
    return testing::stored_trial_ids(aggregator_->address());
  }
  static std::string metrics() {
    return run_process({"/usr/bin/curl", "-s", "http://" + aggregator_->metrics() + "/metrics"})
        .out;
  }

  static std::string dir_, pki_, config_;
  static ServiceProcess* aggregator_;
};
std::string SecureFleet::dir_, SecureFleet::pki_, SecureFleet::config_;
ServiceProcess* SecureFleet::aggregator_ = nullptr;

TEST_F(SecureFleet, ARobotWithItsOwnCredentialsIsStoredExactlyOnce) {
  const auto result = run_process(secure("robot-", "robot", 2, 20));
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;  // every outcome acknowledged
  const std::multiset<std::string> expected = testing::journalled_trial_ids(dir_ + "/robot");
  ASSERT_FALSE(expected.empty());
  std::multiset<std::string> ids;
  EXPECT_TRUE(eventually(
      [&] {
        ids = stored();
        return with_prefix(ids, "robot-0/") == expected;
      },
      10s, "the robot's outcomes stored"));
  EXPECT_EQ(ids.size(), std::set<std::string>(ids.begin(), ids.end()).size()) << "duplicates";
}

TEST_F(SecureFleet, AParticipantWithoutCredentialsStoresNothingAndCannotAcknowledge) {
  // No credentials: its outcomes go nowhere (fleet_load exits 1: none acknowledged).
  const auto intruder = run_process(robot("intruder-", "intruder", 1.5, 3));
  EXPECT_EQ(intruder.exit_code, 1) << intruder.out << intruder.err;
  EXPECT_TRUE(with_prefix(stored(), "intruder-").empty());

  // Then it acknowledges a real robot's outcomes (it publishes under robot-0's trial ids too)
  // while no aggregator is up, in a domain of their own. Had the robot taken one of those
  // acknowledgements, it would have stopped publishing that outcome, and the aggregator that
  // starts afterwards would never store it.
  const std::vector<std::string> domain = {"--dds-domain", "7"};
  BackgroundProcess real(secure("robot-", "acked-robot", 2, 60, domain), dir_ + "/real.log");
  const auto forger =
      run_process(robot("robot-", "forger", 3, 1, {"--forge-acks", "--dds-domain", "7"}));
  const std::multiset<std::string> forged = testing::journalled_trial_ids(dir_ + "/forger");
  ServiceProcess late({testing::binary("seek-aggregator"), "--listen", "127.0.0.1:0", "--db",
                       dir_ + "/late.db", "--fleet", kFleet, "--dds-domain", "7", "--dds-config",
                       config_, "--fleet-credentials", pki_ + "/members/aggregator"},
                      dir_ + "/late.log");
  EXPECT_EQ(real.wait(), 0) << real.log();  // every outcome acknowledged, by `late`
  const std::multiset<std::string> expected = testing::journalled_trial_ids(dir_ + "/acked-robot");
  ASSERT_FALSE(expected.empty());
  std::multiset<std::string> ids;
  EXPECT_TRUE(eventually(
      [&] {
        ids = testing::stored_trial_ids(late.address());
        return ids == expected;
      },
      10s, "exactly the real robot's outcomes stored"));
  // The forger published 3 s of trials under robot-0's ids, the robot 2 s: none of the rest.
  EXPECT_GT(forged.size(), expected.size()) << forger.out << forger.err;
  EXPECT_EQ(ids.size(), expected.size());
}

TEST_F(SecureFleet, ExpiredOrRevokedCredentialsCannotJoin) {
  const auto expired = run_process(secure("expired-", "expired", 1, 1));
  EXPECT_EQ(expired.exit_code, 2) << expired.out << expired.err;
  EXPECT_NE(expired.err.find("certificate has expired"), std::string::npos) << expired.err;

  const auto revoked = run_process(secure("revoked-", "revoked", 1.5, 3));
  EXPECT_EQ(revoked.exit_code, 1) << revoked.out << revoked.err;  // nothing acknowledged
  EXPECT_TRUE(with_prefix(stored(), "revoked-").empty());
}

TEST_F(SecureFleet, ARobotPublishingUnderAnotherRobotsIdIsRefusedAndCounted) {
  const auto borrower =
      run_process(secure("borrower-", "borrower", 1.5, 3, {"--claim-robot-id", "robot-9"}));
  EXPECT_EQ(borrower.exit_code, 1) << borrower.out << borrower.err;
  EXPECT_TRUE(with_prefix(stored(), "robot-9/").empty());
  EXPECT_NE(metrics().find("seek_outcomes_refused_total{reason=\"wrong_robot\"}"),
            std::string::npos);
}

TEST_F(SecureFleet, ARobotCannotWriteAcknowledgementsEvenWithForgedPermissions) {
  const auto forger = run_process(secure("forger-", "forger-own", 1, 1, {"--forge-acks"}));
  EXPECT_EQ(forger.exit_code, 2) << forger.out << forger.err;
  EXPECT_NE(forger.err.find("Not Allowed By Security"), std::string::npos) << forger.err;

  // Permissions of its own making, granting OutcomeAck, signed by a CA it made itself.
  const std::string member = pki_ + "/members/forger-0";
  std::string permissions = testing::read_file(member + "/permissions.xml");
  const std::string publishes = "<topic>seek_TrialOutcome</topic>";
  permissions.replace(permissions.find(publishes), publishes.size(),
                      publishes + "<topic>seek_OutcomeAck</topic>");
  const std::string own = dir_ + "/own-ca";
  std::filesystem::create_directories(own);
  {
    std::ofstream out(own + "/permissions.xml");
    out << permissions;
  }
  const auto signed_ = run_process(
      {"/bin/sh", "-c",
       "cd '" + own +
           "' && openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes "
           "-keyout ca.key -out ca.pem -days 1 -subj '/CN=not the fleet' 2>/dev/null && "
           "openssl smime -sign -in permissions.xml -text -out '" +
           member + "/permissions.p7s' -signer ca.pem -inkey ca.key"});
  ASSERT_EQ(signed_.exit_code, 0) << signed_.err;
  const auto forged = run_process(secure("forger-", "forger-forged", 1, 1, {"--forge-acks"}));
  EXPECT_EQ(forged.exit_code, 2) << forged.out << forged.err;
  EXPECT_NE(forged.err.find("refused these credentials"), std::string::npos) << forged.err;
}

}  // namespace
}  // namespace seek
