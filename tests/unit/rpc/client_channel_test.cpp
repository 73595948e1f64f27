// The client end of the RPC shell against a real GrpcHost on loopback: plaintext, TLS and
// mTLS, and settings that cannot work refused by name before any call.

#include "services/rpc/client_channel.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "grpc/health/v1/health.grpc.pb.h"
#include "services/base/error.h"
#include "services/base/files.h"
#include "services/rpc/grpc_host.h"
#include "tests/support/process.h"
#include "tests/support/tls_certificates.h"

namespace seek::rpc {
namespace {

using ::testing::HasSubstr;

std::string error_of(const ClientTls& tls) {
  try {
    open_client_channel("127.0.0.1:1", tls);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

grpc::Status check_health(const std::string& address, const ClientTls& tls) {
  auto stub = grpc::health::v1::Health::NewStub(open_client_channel(address, tls));
  grpc::ClientContext context;
  set_deadline(context, 10);
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (status.ok() && response.status() != grpc::health::v1::HealthCheckResponse::SERVING) {
    return {grpc::StatusCode::UNKNOWN, "not serving"};
  }
  return status;
}

std::unique_ptr<GrpcHost> start_host(const HostOptions& options) {
  return std::make_unique<GrpcHost>(options, std::vector<grpc::Service*>{}, "seek.test", nullptr,
                                    "rpc_tests");
}

TEST(ClientChannel, IncompleteTlsSettingsAreRefusedByName) {
  EXPECT_THAT(error_of({"", "client.pem", ""}), HasSubstr("tls-key"));
  EXPECT_THAT(error_of({"", "", "client.key"}), HasSubstr("tls-cert"));
  EXPECT_THAT(error_of({"", "client.pem", "client.key"}), HasSubstr("tls-ca: mTLS needs the CA"));
}

TEST(ClientChannel, AnUnreadableCertificateNamesTheFile) {
  EXPECT_THAT(error_of({"/nonexistent/ca.pem", "", ""}),
              HasSubstr("/nonexistent/ca.pem: cannot open"));
}

TEST(ClientChannel, PlaintextReachesAPlaintextHost) {
  HostOptions options;
  options.listen = "127.0.0.1:0";
  const auto host = start_host(options);
  const grpc::Status status = check_health(host->address(), {});
  EXPECT_TRUE(status.ok()) << status.error_message();
}

TEST(ClientChannel, TlsAndMtlsReachASecuredHostAndAClientWithoutACertificateIsRefused) {
  const std::string dir = testing::scratch_directory("ClientChannelTls");
  ASSERT_EQ(testing::make_tls_certificates(dir), "");
  HostOptions options;
  options.listen = "127.0.0.1:0";
  options.tls_certificate_pem = read_text_file(dir + "/server.pem");
  options.tls_private_key_pem = read_text_file(dir + "/server.key");

  {  // TLS: the client trusts the CA.
    const auto host = start_host(options);
    const grpc::Status status = check_health(host->address(), {dir + "/ca.pem", "", ""});
    EXPECT_TRUE(status.ok()) << status.error_message();
    EXPECT_FALSE(check_health(host->address(), {}).ok())
        << "plaintext must not reach a TLS listener";
  }
  {  // mTLS: the host asks for a client certificate signed by the CA.
    options.tls_client_ca_pem = read_text_file(dir + "/ca.pem");
    const auto host = start_host(options);
    const grpc::Status with =
        check_health(host->address(), {dir + "/ca.pem", dir + "/client.pem", dir + "/client.key"});
    EXPECT_TRUE(with.ok()) << with.error_message();
    EXPECT_FALSE(check_health(host->address(), {dir + "/ca.pem", "", ""}).ok());
  }
}

}  // namespace
}  // namespace seek::rpc
