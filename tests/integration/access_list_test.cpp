// The access list of the shared RPC shell (--access-list): seek-planner and seek-aggregator
// over mTLS with the fleet's certificates (deploy/pki/seek-pki), and each refusal.

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "seek/v1/aggregator.grpc.pb.h"
#include "seek/v1/planner.grpc.pb.h"
#include "services/planner/convert/skill_convert.h"
#include "services/rpc/client_channel.h"
#include "tests/support/background_process.h"
#include "tests/support/dds_config.h"
#include "tests/support/example_skill.h"
#include "tests/support/fleet_pki.h"
#include "tests/support/process.h"

namespace seek {
namespace {

using testing::ServiceProcess;

constexpr const char* kAccessList =
    "# who may call what\n"
    "operator   planning statistics admin\n"
    "robot-*    planning statistics   # every robot of the fleet\n"
    "viewer     statistics\n";

class AccessListTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test in its own process, in parallel: one folder per process.
    dir_ = testing::scratch_directory("AccessList." + std::to_string(getpid()));
    pki_ = dir_ + "/pki";
    testing::seek_pki("init", pki_, {"--fleet", "access-test"});
    testing::seek_pki("server", pki_, {"planner"});
    testing::seek_pki("aggregator", pki_, {"aggregator"});
    for (const char* client : {"operator", "viewer", "stranger"})
      testing::seek_pki("client", pki_, {client});
    testing::seek_pki("robot", pki_, {"robot-3"});
    std::ofstream(dir_ + "/access.list") << kAccessList;

    planner_ = new ServiceProcess(with_tls("seek-planner", "planner", {}), dir_ + "/planner.log");
    aggregator_ =
        new ServiceProcess(with_tls("seek-aggregator", "aggregator",
                                    {"--db", dir_ + "/trials.db", "--fleet", "access-test",
                                     "--dds-config", testing::dds_test_config()}),
                           dir_ + "/aggregator.log");
  }
  static void TearDownTestSuite() {
    delete planner_;
    delete aggregator_;
  }

  static std::vector<std::string> with_tls(const std::string& program, const std::string& member,
                                           std::vector<std::string> extra,
                                           const std::string& access_list = "/access.list") {
    const std::string folder = pki_ + "/members/" + member;
    std::vector<std::string> args = {testing::binary(program),
                                     "--listen",
                                     "127.0.0.1:0",
                                     "--metrics",
                                     "off",
                                     "--tls-cert",
                                     folder + "/cert.pem",
                                     "--tls-key",
                                     folder + "/key.pem",
                                     "--tls-client-ca",
                                     folder + "/identity_ca.pem",
                                     "--access-list",
                                     dir_ + access_list};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }

  static rpc::ClientTls as(const std::string& client) {
    const std::string folder = pki_ + "/members/" + client;
    return {folder + "/identity_ca.pem", folder + "/cert.pem", folder + "/key.pem"};
  }

  static grpc::Status plan(const std::string& client) {
    auto stub = v1::Planner::NewStub(rpc::open_client_channel(planner_->address(), as(client)));
    grpc::ClientContext context;
    rpc::set_deadline(context, 30);
    v1::PlanRequest request;
    *request.mutable_skill() = convert::to_proto(testing::example_skill());
    request.mutable_options()->mutable_tshix()->set_samples(50);
    v1::SearchPlan plan;
    return stub->PlanSearch(&context, request, &plan);
  }

  static std::unique_ptr<v1::Aggregator::Stub> aggregator(const std::string& client) {
    return v1::Aggregator::NewStub(rpc::open_client_channel(aggregator_->address(), as(client)));
  }

  static grpc::Status publish(const std::string& client) {
    grpc::ClientContext context;
    rpc::set_deadline(context, 10);
    v1::PublishSkillRequest request;
    *request.mutable_skill() = convert::to_proto(testing::example_skill());
    request.set_family("peg");
    v1::SkillVersion version;
    return aggregator(client)->PublishSkill(&context, request, &version);
  }

  static grpc::Status stats(const std::string& client) {
    grpc::ClientContext context;
    rpc::set_deadline(context, 10);
    v1::StatsReply reply;
    return aggregator(client)->GetStats(&context, v1::StatsRequest(), &reply);
  }

  static int published_versions() {
    grpc::ClientContext context;
    rpc::set_deadline(context, 10);
    v1::ListSkillsRequest request;
    request.set_family("peg");
    v1::ListSkillsReply reply;
    const grpc::Status status = aggregator("operator")->ListSkills(&context, request, &reply);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return reply.versions_size();
  }

  static inline std::string dir_, pki_;
  static inline ServiceProcess* planner_ = nullptr;
  static inline ServiceProcess* aggregator_ = nullptr;
};

TEST_F(AccessListTest, ListedClientsPlanAndAPrefixAdmitsEveryRobot) {
  const grpc::Status by_operator = plan("operator");
  EXPECT_TRUE(by_operator.ok()) << by_operator.error_message();
  const grpc::Status by_robot = plan("robot-3");
  EXPECT_TRUE(by_robot.ok()) << by_robot.error_message();
}

TEST_F(AccessListTest, AClientWithoutPlanningIsDeniedAndTheRefusalSaysWhatToChange) {
  const grpc::Status status = plan("viewer");
  EXPECT_EQ(status.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_NE(status.error_message().find("'viewer' may not make planning calls (PlanSearch)"),
            std::string::npos)
      << status.error_message();
  EXPECT_NE(status.error_message().find("add planning to the line for 'viewer'"), std::string::npos)
      << status.error_message();
}

TEST_F(AccessListTest, AClientOfTheFleetCaThatIsNotListedIsDenied) {
  const grpc::Status status = plan("stranger");
  EXPECT_EQ(status.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_NE(status.error_message().find("'stranger' is not on the access list"), std::string::npos)
      << status.error_message();
  EXPECT_EQ(stats("stranger").error_code(), grpc::StatusCode::PERMISSION_DENIED);
}

TEST_F(AccessListTest, OnlyAdminClientsPublishSkillsAndRefusedPublicationsChangeNothing) {
  const int before = published_versions();
  EXPECT_TRUE(stats("viewer").ok());
  EXPECT_EQ(publish("viewer").error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(publish("robot-3").error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(published_versions(), before);
  const grpc::Status by_operator = publish("operator");
  EXPECT_TRUE(by_operator.ok()) << by_operator.error_message();
  EXPECT_EQ(published_versions(), before + 1);
}

TEST_F(AccessListTest, ACertificateFromAnotherCaDoesNotGetPastTheHandshake) {
  const std::string other = dir_ + "/other-pki";
  testing::seek_pki("init", other, {"--fleet", "elsewhere"});
  testing::seek_pki("client", other, {"operator"});  // the same name, another CA
  rpc::ClientTls tls = as("operator");
  tls.cert = other + "/members/operator/cert.pem";
  tls.key = other + "/members/operator/key.pem";
  auto stub = v1::Aggregator::NewStub(rpc::open_client_channel(aggregator_->address(), tls));
  grpc::ClientContext context;
  rpc::set_deadline(context, 10);
  v1::StatsReply reply;
  EXPECT_EQ(stub->GetStats(&context, v1::StatsRequest(), &reply).error_code(),
            grpc::StatusCode::UNAVAILABLE);
}

TEST_F(AccessListTest, AServiceRefusesToStartWithAnAccessListButNoClientCertificates) {
  const testing::ProcessResult result =
      testing::run_process({testing::binary("seek-planner"), "--listen", "127.0.0.1:0", "--metrics",
                            "off", "--access-list", dir_ + "/access.list"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--access-list: needs --tls-client-ca"), std::string::npos)
      << result.err;
}

// A secured aggregator serves its dashboard over HTTPS with its own certificate, off loopback
// too, to the fleet's clients whom the access list lets read; seekctl reads it with the same TLS
// options it gives gRPC.
TEST_F(AccessListTest, ASecuredAggregatorServesItsDashboardOverHttpsToReadersOnTheList) {
  const ServiceProcess secured(
      with_tls("seek-aggregator", "aggregator",
               {"--db", dir_ + "/https.db", "--http", "0.0.0.0:0", "--fleet", "access-https",
                "--dds-config", testing::dds_test_config()}),
      dir_ + "/https.log");
  const std::optional<std::string> port =
      secured.find_in_log("dashboard on https://0\\.0\\.0\\.0:([0-9]+)/");
  ASSERT_TRUE(port) << "no HTTPS dashboard in " << dir_ << "/https.log";
  const auto robots = [&](const std::string& client, bool certificate) {
    const std::string folder = pki_ + "/members/" + client;
    std::vector<std::string> args = {testing::binary("seekctl"),
                                     "robots",
                                     "--dashboard",
                                     "127.0.0.1:" + *port,
                                     "--timeout",
                                     "10",
                                     "--tls-ca",
                                     folder + "/identity_ca.pem"};
    if (certificate) {
      args.insert(args.end(),
                  {"--tls-cert", folder + "/cert.pem", "--tls-key", folder + "/key.pem"});
    }
    return testing::run_process(args);
  };
  const auto viewer = robots("viewer", true);
  EXPECT_EQ(viewer.exit_code, 0) << viewer.err;
  const auto stranger = robots("stranger", true);
  EXPECT_EQ(stranger.exit_code, 1);
  EXPECT_NE(stranger.err.find("answered 403"), std::string::npos) << stranger.err;
  EXPECT_NE(stranger.err.find("stranger"), std::string::npos) << stranger.err;
  // Without a client certificate the handshake itself is refused.
  const auto anonymous = robots("viewer", false);
  EXPECT_EQ(anonymous.exit_code, 1);
  EXPECT_NE(anonymous.err.find("cannot read https://127.0.0.1:" + *port), std::string::npos)
      << anonymous.err;
  // Plaintext to the HTTPS port gets no dashboard.
  const auto plaintext = testing::run_process({testing::binary("seekctl"), "robots", "--dashboard",
                                               "127.0.0.1:" + *port, "--timeout", "10"});
  EXPECT_EQ(plaintext.exit_code, 1) << plaintext.out;
}

// Without TLS the dashboard is plaintext, and stays on loopback.
TEST_F(AccessListTest, APlaintextDashboardStaysOnLoopback) {
  const testing::ProcessResult result = testing::run_process(
      {testing::binary("seek-aggregator"), "--listen", "127.0.0.1:0", "--metrics", "off", "--db",
       dir_ + "/open.db", "--http", "0.0.0.0:0", "--fleet", "access-test"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("without --tls-cert the dashboard is plaintext HTTP and is served on "
                            "loopback only"),
            std::string::npos)
      << result.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/open.db"));
}

TEST_F(AccessListTest, ABadAccessListNamesItsFileLineAndField) {
  std::ofstream(dir_ + "/bad.list") << "operator planning\nviewer statistic\n";
  const testing::ProcessResult result =
      testing::run_process(with_tls("seek-planner", "planner", {}, "/bad.list"));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find(dir_ + "/bad.list:2: class: 'statistic' is not one of planning, "
                                   "statistics, admin"),
            std::string::npos)
      << result.err;
}

// seekctl tells a refused handshake apart from no server, and says which TLS option to change.
TEST_F(AccessListTest, SeekctlSaysWhichTlsOptionARefusedConnectionWants) {
  const auto health = [](std::vector<std::string> tls) {
    std::vector<std::string> args = {testing::binary("seekctl"), "health",    "--server",
                                     planner_->address(),        "--timeout", "5"};
    args.insert(args.end(), tls.begin(), tls.end());
    return testing::run_process(args);
  };
  const std::string operator_folder = pki_ + "/members/operator";
  const std::string ca = operator_folder + "/identity_ca.pem";

  const auto plaintext = health({});
  EXPECT_EQ(plaintext.exit_code, 1);
  EXPECT_NE(plaintext.err.find("closed a plaintext connection"), std::string::npos)
      << plaintext.err;
  EXPECT_NE(plaintext.err.find("pass --tls-ca"), std::string::npos) << plaintext.err;
  EXPECT_EQ(plaintext.err.find("is it running?"), std::string::npos) << plaintext.err;

  const auto without_certificate = health({"--tls-ca", ca});
  EXPECT_EQ(without_certificate.exit_code, 1);
  EXPECT_NE(without_certificate.err.find("pass --tls-cert and --tls-key"), std::string::npos)
      << without_certificate.err;

  const std::string other = dir_ + "/stranger-pki";
  testing::seek_pki("init", other, {"--fleet", "stranger"});
  const auto wrong_ca =
      health({"--tls-ca", other + "/ca/identity/ca.pem", "--tls-cert",
              operator_folder + "/cert.pem", "--tls-key", operator_folder + "/key.pem"});
  EXPECT_EQ(wrong_ca.exit_code, 1);
  EXPECT_NE(wrong_ca.err.find("is not signed by the CA of --tls-ca"), std::string::npos)
      << wrong_ca.err;

  const auto admitted = health({"--tls-ca", ca, "--tls-cert", operator_folder + "/cert.pem",
                                "--tls-key", operator_folder + "/key.pem"});
  EXPECT_EQ(admitted.exit_code, 0) << admitted.err;
}

}  // namespace
}  // namespace seek
