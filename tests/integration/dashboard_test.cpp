// seek-aggregator's dashboard. Its JSON on a real cpp-httplib server on loopback answers as the
// gRPC service does and names a bad parameter, and its event stream brings each news once.
// Then the page over HTTPS in a real browser (headless Chromium, trusting the server's key)
// against a seek-aggregator process fed by a campaign (seek-agent against seek-sim, and
// simulated agents): the rendered DOM lists the robots and draws rates with intervals, and a
// screenshot stays in the test's scratch folder. A browser without the client certificate a
// dashboard asks for is refused.

#include "services/aggregator/dashboard.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <regex>
#include <thread>

#include "services/aggregator/aggregator_server.h"
#include "services/aggregator/sqlite_trial_store.h"
#include "services/base/error.h"
#include "tests/support/background_process.h"
#include "tests/support/dds_config.h"
#include "tests/support/eventually.h"
#include "tests/support/process.h"
#include "tests/support/tls_certificates.h"

namespace seek::aggregate {
namespace {

using namespace std::chrono_literals;
using google::protobuf::util::MessageDifferencer;

struct Http {
  int status = 0;
  std::string body;
};

// `curl`: more of curl's options (a CA to trust, a client certificate).
Http get(const std::string& url, const std::vector<std::string>& curl = {}) {
  std::vector<std::string> args = {"/usr/bin/curl", "-s", "--max-time", "10", "-w",
                                   "\n%{http_code}"};
  args.insert(args.end(), curl.begin(), curl.end());
  args.push_back(url);
  const auto r = testing::run_process(args);
  const auto split = r.out.rfind('\n');
  if (split == std::string::npos) return {};
  return {std::atoi(r.out.c_str() + split + 1), r.out.substr(0, split)};
}

v1::TrialRecord record(int i) {
  v1::TrialRecord r;
  r.set_robot_id(i % 2 ? "cell-a" : "cell-b");
  r.set_trial_id(r.robot_id() + "/1/" + std::to_string(i));
  r.set_campaign(1);
  r.set_planner(i % 3 ? "tshix" : "spiral");
  if (r.planner() == "tshix") r.mutable_options()->mutable_tshix()->set_samples(300);
  r.set_success(i % 4 != 0);
  r.set_outcome(r.success() ? "success" : "plan exhausted");
  r.set_time_to_success(r.success() ? 2.0 + i : 0);
  r.set_finished_at(1.7e9 + i);
  return r;
}

TEST(Dashboard, ItsJsonIsWhatTheGrpcServiceAnswersAndABadParameterIsNamed) {
  const std::string dir = testing::scratch_directory("Dashboard.Json");
  {
    SqliteTrialStore store(dir + "/trials.db");
    std::vector<v1::TrialRecord> records;
    for (int i = 1; i <= 30; ++i) records.push_back(record(i));
    store.insert(records, 1);
  }
  AggregatorOptions options;
  options.listen = "127.0.0.1:0";
  options.metrics_listen.clear();
  options.database = dir + "/trials.db";
  options.listener.fleet.fleet = "dashboard-json";
  options.listener.fleet.config = testing::dds_test_config();
  options.dashboard.listen = "127.0.0.1:0";
  AggregatorServer server(options);
  const std::string base = "http://" + server.dashboard_address();

  v1::StatsRequest request;
  request.add_group_by("planner");
  request.mutable_filter()->set_robot_id("cell-a");
  const Http stats = get(base + "/api/stats?group_by=planner&robot=cell-a");
  ASSERT_EQ(stats.status, 200) << stats.body;
  v1::StatsReply parsed;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(stats.body, &parsed).ok()) << stats.body;
  EXPECT_TRUE(MessageDifferencer::Equals(parsed, server.store().stats(request)));
  EXPECT_EQ(parsed.rows_size(), 2);

  const Http trials = get(base + "/api/trials?limit=5&planner=tshix");
  ASSERT_EQ(trials.status, 200) << trials.body;
  v1::ListTrialsReply listed;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(trials.body, &listed).ok());
  ASSERT_EQ(listed.trials_size(), 5);
  EXPECT_EQ(listed.trials(0).trial_id(), "cell-a/1/29");  // newest first

  const Http page = get(base + "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("<title>seek fleet</title>"), std::string::npos);
  EXPECT_EQ(get(base + "/dashboard.js").status, 200);
  EXPECT_EQ(get(base + "/api/robots").status, 200);
  // The page colours outcomes from seek's one table of outcome classes.
  const Http about = get(base + "/api/about");
  ASSERT_EQ(about.status, 200);
  google::protobuf::Struct about_body;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(about.body, &about_body).ok());
  const auto& classes = about_body.fields().at("outcome_classes").struct_value().fields();
  EXPECT_EQ(classes.at("success").string_value(), "success");
  EXPECT_EQ(classes.at("plan exhausted").string_value(), "failure");
  EXPECT_EQ(classes.at("link quality").string_value(), "ended");

  // seekctl reads the same replies from the dashboard as from gRPC.
  for (const std::vector<std::string>& command :
       {std::vector<std::string>{"trials", "--planner", "tshix", "--robot", "cell-a", "-n", "7"},
        std::vector<std::string>{"stats", "--by", "planner,samples", "--since", "1700000005"},
        std::vector<std::string>{"robots"}}) {
    auto run = [&](const std::string& flag, const std::string& address) {
      std::vector<std::string> argv = {testing::binary("seekctl")};
      argv.insert(argv.end(), command.begin(), command.end());
      argv.insert(argv.end(), {"--format", "json", flag, address});
      return testing::run_process(argv);
    };
    const auto over_grpc = run("--server", server.address());
    const auto over_http = run("--dashboard", server.dashboard_address());
    EXPECT_EQ(over_http.exit_code, 0) << command[0] << ": " << over_http.err;
    // As JSON values: protobuf writes a map's entries in no fixed order.
    google::protobuf::Struct from_http, from_grpc;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(over_http.out, &from_http).ok());
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(over_grpc.out, &from_grpc).ok());
    EXPECT_TRUE(MessageDifferencer::Equals(from_http, from_grpc)) << command[0] << ":\n"
                                                                  << over_http.out << "\n"
                                                                  << over_grpc.out;
  }
  const auto nothing =
      testing::run_process({testing::binary("seekctl"), "robots", "--dashboard", "127.0.0.1:1"});
  EXPECT_EQ(nothing.exit_code, 1);
  EXPECT_NE(nothing.err.find("running with --http?"), std::string::npos) << nothing.err;

  // Bad input: 400 naming the parameter; unknown pages and missing traces: 404 saying why.
  const Http samples = get(base + "/api/stats?samples=many");
  EXPECT_EQ(samples.status, 400);
  EXPECT_NE(samples.body.find("samples: expected a whole number, got 'many'"), std::string::npos)
      << samples.body;
  const Http key = get(base + "/api/stats?group_by=planner,colour");
  EXPECT_EQ(key.status, 400);
  EXPECT_NE(key.body.find("group_by[1]: unknown key 'colour'"), std::string::npos) << key.body;
  EXPECT_EQ(get(base + "/api/trials?limit=5000").status, 400);
  EXPECT_EQ(get(base + "/nothing-here").status, 404);
  const Http trace = get(base + "/trace.svg?trial=cell-a/1/1");
  EXPECT_EQ(trace.status, 404);
  EXPECT_NE(trace.body.find("--traces"), std::string::npos) << trace.body;
}

TEST(Dashboard, ItsEventStreamBringsTheRobotsAtOnceAndThenEachNewTrial) {
  const std::string dir = testing::scratch_directory("Dashboard.Events");
  SqliteTrialStore store(dir + "/trials.db");
  store.insert({record(1)}, 1);
  DashboardOptions options;
  options.listen = "127.0.0.1:0";
  auto dashboard = std::make_unique<Dashboard>(options, store, [] {
    v1::RobotStatus robot;
    robot.set_robot_id("cell-a");
    robot.set_alive(true);
    return std::vector<v1::RobotStatus>{robot};
  });
  testing::BackgroundProcess stream(
      {"/usr/bin/curl", "-sN", "http://" + dashboard->address() + "/api/events"},
      dir + "/events.txt");
  // At once: the robots and the newest trial.
  stream.await_log(
      "id: 1\nevent: fleet\ndata: \\{\"robots\":\\{\"robots\":\\[\\{\"robot_id\":\"cell-a\"");
  EXPECT_NE(stream.log().find("\"newest\":{\"trial_id\":\"cell-a/1/1\"}"), std::string::npos)
      << stream.log();
  // A trial stored is news, within the stream's second.
  store.insert({record(2)}, 1);
  stream.await_log("id: 2\nevent: fleet\ndata: .*\"newest\":\\{\"trial_id\":\"cell-b/1/2\"\\}");
  // Nothing new, no event: the next one is only a heartbeat, 15 s on.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_EQ(stream.log().find("id: 3"), std::string::npos) << stream.log();
  // The dashboard stops with a page still following it, and the page sees the stream end.
  dashboard.reset();
  EXPECT_EQ(stream.wait(), 0);
}

TEST(Dashboard, AnAddressInUseIsAClearError) {
  AggregatorOptions options;
  options.listen = "127.0.0.1:0";
  options.metrics_listen.clear();
  options.database = testing::scratch_directory("Dashboard.InUse") + "/trials.db";
  options.listener.fleet.fleet = "dashboard-in-use";
  options.listener.fleet.config = testing::dds_test_config();
  options.dashboard.listen = "127.0.0.1:0";
  AggregatorServer first(options);
  options.dashboard.listen = first.dashboard_address();
  try {
    AggregatorServer second(options);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(first.dashboard_address()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--http"), std::string::npos) << e.what();
  }
}

const std::string kChromium = "/usr/bin/chromium";

// Headless Chromium trusting the server's key alone (by its SPKI hash, as
// --ignore-certificate-errors-spki-list takes it), with its own profile.
std::vector<std::string> headless_chromium(const std::string& profile,
                                           const std::string& server_certificate) {
  const testing::ProcessResult spki = testing::run_process(
      {"/bin/sh", "-c",
       "openssl x509 -in '" + server_certificate +
           "' -pubkey -noout | openssl pkey -pubin -outform der | openssl dgst -sha256 -binary "
           "| openssl enc -base64"});
  if (spki.exit_code != 0 || spki.out.size() < 40)
    throw std::runtime_error("cannot hash the server's key: " + spki.err);
  return {kChromium,
          "--headless",
          "--no-sandbox",
          "--disable-gpu",
          "--user-data-dir=" + profile,
          "--window-size=1300,1300",
          "--virtual-time-budget=5000",
          "--ignore-certificate-errors-spki-list=" + spki.out.substr(0, spki.out.find('\n'))};
}

TEST(DashboardInABrowser, ListsTheRobotsAndDrawsRatesWithIntervalsFromALiveCampaignOverHttps) {
  if (!std::filesystem::exists(kChromium)) GTEST_SKIP() << "chromium is not installed";
  const std::string dir = testing::scratch_directory("DashboardInABrowser.Campaign");
  const std::string config = testing::dds_test_config();
  const std::string traces = dir + "/traces";
  std::filesystem::create_directories(traces);
  const std::string tls = dir + "/tls";
  ASSERT_EQ(testing::make_tls_certificates(tls), "");
  testing::ServiceProcess aggregator(
      {testing::binary("seek-aggregator"), "--listen", "127.0.0.1:0", "--metrics", "off", "--db",
       dir + "/trials.db", "--http", "127.0.0.1:0", "--traces", traces, "--tls-cert",
       tls + "/server.pem", "--tls-key", tls + "/server.key", "--fleet", "dashboard-browser",
       "--dds-config", config},
      dir + "/aggregator.log");
  const std::string dashboard =
      aggregator.await_log("dashboard on https://(127\\.0\\.0\\.1:[0-9]+)/");
  // Simulated agents first (more robots, more outcomes), then a real cell: its trials are the
  // newest, so the recent trials list them.
  testing::BackgroundProcess load(
      {testing::binary("fleet_load"), "--agents", "3", "--seconds", "3", "--outcome-period", "0.3",
       "--state-rate", "20", "--folder", dir + "/load", "--robot-prefix", "cell-sim-", "--fleet",
       "dashboard-browser", "--dds-config", config},
      dir + "/load.log");
  EXPECT_EQ(load.wait(), 0) << load.log();
  // The real cell: seek-agent against seek-sim, writing traces where the aggregator reads them.
  testing::AgentProcess agent(
      {"--skill", std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/skills/example_skill.json",
       "--journal", dir + "/agent.journal", "--samples", "100", "--max-continuations", "0",
       "--trace", traces, "--robot-id", "cell-real", "--fleet", "dashboard-browser", "--dds-config",
       config},
      dir + "/agent.log");
  testing::BackgroundProcess sim(
      testing::sim_args(agent.fri_port(), 2, 0.0, 0.003, 0.002, dir + "/sim"), dir + "/sim.log");
  EXPECT_EQ(agent.wait(), 0) << agent.log();

  // A snapshot: the page draws the first news of its event stream and closes it (Chromium's
  // virtual time stands still while a stream is open).
  const std::string url = "https://" + dashboard + "/?snapshot";
  const auto with = [&](std::vector<std::string> args, const std::string& last) {
    const auto browser = headless_chromium(dir + "/profile", tls + "/server.pem");
    args.insert(args.begin(), browser.begin(), browser.end());
    args.push_back(last);
    args.push_back(url);
    return args;
  };
  const testing::ProcessResult dom = testing::run_process(with({}, "--dump-dom"));
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  // The robots, each with a row.
  for (const std::string robot : {"cell-real", "cell-sim-0", "cell-sim-1", "cell-sim-2"})
    EXPECT_NE(dom.out.find("data-robot=\"" + robot + "\""), std::string::npos) << robot;
  // A rate drawn with its interval: low <= rate <= high, and the label says both.
  const std::regex rate(
      "class=\"rate\" data-group=\"([^\"]+)\" data-rate=\"([0-9.e-]+)\" "
      "data-low=\"([0-9.e-]+)\" data-high=\"([0-9.e-]+)\"");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(dom.out, match, rate)) << dom.out;
  const double estimate = std::stod(match[2]), low = std::stod(match[3]),
               high = std::stod(match[4]);
  EXPECT_LE(low, estimate);
  EXPECT_LE(estimate, high);
  EXPECT_LT(low, high);
  // Outcomes coloured by the served classes (without them every one would be "ended").
  EXPECT_TRUE(std::regex_search(dom.out, std::regex("class=\"outcome (success|failure)\"")));
  EXPECT_NE(dom.out.find("class=\"interval\""), std::string::npos);
  EXPECT_TRUE(std::regex_search(dom.out, std::regex("[0-9]+ % \\[[0-9]+, [0-9]+\\] of [0-9]+")));
  // The reflex's counts (fleet_load's successes each seat after one or two triggers).
  const std::regex counts("data-triggers=\"([0-9]+)\" data-seated=\"([0-9]+)\"");
  int triggers = 0, seated = 0;
  for (auto it = std::sregex_iterator(dom.out.begin(), dom.out.end(), counts);
       it != std::sregex_iterator(); ++it) {
    triggers += std::stoi((*it)[1]);
    seated += std::stoi((*it)[2]);
  }
  EXPECT_GT(seated, 0);
  EXPECT_LT(seated, triggers);
  EXPECT_TRUE(std::regex_search(dom.out, std::regex("reflex [0-9]+, [0-9]+ seated")));
  // The real trials open their trace figures.
  std::smatch link;
  ASSERT_TRUE(
      std::regex_search(dom.out, link, std::regex("/trace\\.svg\\?trial=cell-real%2F[0-9]+%2F1")))
      << dom.out;
  const Http figure = get("https://" + dashboard + link[0].str(), {"--cacert", tls + "/ca.pem"});
  EXPECT_EQ(figure.status, 200) << figure.body;
  EXPECT_NE(figure.body.find("<svg"), std::string::npos);
  EXPECT_EQ(dom.out.find("class=\"stale\""), std::string::npos) << "the page lost its server";

  const std::string screenshot = dir + "/dashboard.png";
  const testing::ProcessResult shot = testing::run_process(with({}, "--screenshot=" + screenshot));
  EXPECT_EQ(shot.exit_code, 0) << shot.err;
  EXPECT_GT(std::filesystem::file_size(screenshot), 10000u);
  std::cout << "screenshot: " << screenshot << "\n";
  EXPECT_EQ(sim.wait(), 0);
}

// With the fleet's client CA, a browser without a client certificate gets no dashboard: the
// handshake is refused. A client with one reads it.
TEST(DashboardInABrowser, WithoutAClientCertificateTheBrowserIsRefused) {
  if (!std::filesystem::exists(kChromium)) GTEST_SKIP() << "chromium is not installed";
  const std::string dir = testing::scratch_directory("DashboardInABrowser.Refused");
  const std::string tls = dir + "/tls";
  ASSERT_EQ(testing::make_tls_certificates(tls), "");
  testing::ServiceProcess aggregator(
      {testing::binary("seek-aggregator"), "--listen", "127.0.0.1:0", "--metrics", "off", "--db",
       dir + "/trials.db", "--http", "127.0.0.1:0", "--tls-cert", tls + "/server.pem", "--tls-key",
       tls + "/server.key", "--tls-client-ca", tls + "/ca.pem", "--fleet", "dashboard-refused",
       "--dds-config", testing::dds_test_config()},
      dir + "/aggregator.log");
  const std::string url =
      "https://" + aggregator.await_log("dashboard on https://(127\\.0\\.0\\.1:[0-9]+)/") + "/";
  std::vector<std::string> args = headless_chromium(dir + "/profile", tls + "/server.pem");
  args.insert(args.end(), {"--dump-dom", url + "?snapshot"});
  const testing::ProcessResult dom = testing::run_process(args);
  EXPECT_EQ(dom.out.find("<table id=\"robots\""), std::string::npos) << dom.out;
  EXPECT_EQ(dom.out.find("seek fleet"), std::string::npos) << dom.out;
  EXPECT_NE(get(url, {"--cacert", tls + "/ca.pem"}).status, 200);
  const Http admitted = get(url, {"--cacert", tls + "/ca.pem", "--cert", tls + "/client.pem",
                                  "--key", tls + "/client.key"});
  EXPECT_EQ(admitted.status, 200);
  EXPECT_NE(admitted.body.find("<table id=\"robots\""), std::string::npos);
}

}  // namespace
}  // namespace seek::aggregate
