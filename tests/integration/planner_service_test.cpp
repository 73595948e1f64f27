// seek.v1.Planner over a real gRPC channel on loopback, against the real server object.

#include <gmock/gmock.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <Eigen/LU>
#include <atomic>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"
#include "seek/v1/planner.grpc.pb.h"
#include "services/demonstration/demonstration_csv.h"
#include "services/planner/convert/plan_convert.h"
#include "services/planner/convert/skill_convert.h"
#include "services/planner/plan/planner.h"
#include "services/planner/server/planner_server.h"
#include "services/rpc/bounded_call.h"
#include "tests/support/eventually.h"
#include "tests/support/process.h"
#include "tests/support/tls_certificates.h"

namespace seek {
namespace {

using ::testing::HasSubstr;
using testing::read_file;
using ::testing::StartsWith;

v1::FitSkillRequest example_fit_request() {
  v1::FitSkillRequest request;
  for (const char* name :
       {"teacher_a_north.csv", "teacher_b_west.csv", "teacher_c_south_irregular.csv"}) {
    const std::string path = std::string(SEEK_SOURCE_DIR) + "/clients/data/demos/peg2d/" + name;
    *request.add_demonstrations() =
        convert::to_proto(parse_demonstration_csv(read_file(path), name));
  }
  request.mutable_options()->add_motion("x");
  request.mutable_options()->add_motion("y");
  request.mutable_options()->add_wrench("fx");
  request.mutable_options()->add_wrench("fy");
  return request;
}

std::chrono::system_clock::time_point in(double seconds) {
  return std::chrono::system_clock::now() +
         std::chrono::microseconds(static_cast<long>(seconds * 1e6));
}

class PlannerServiceTest : public ::testing::Test {
 protected:
  void start(server::ServerOptions options = {}) {
    options.listen = "127.0.0.1:0";
    server_ = std::make_unique<server::PlannerServer>(options);
    grpc::ChannelArguments arguments;
    arguments.SetMaxSendMessageSize(256 << 20);
    arguments.SetMaxReceiveMessageSize(256 << 20);
    channel_ = grpc::CreateCustomChannel(server_->address(), grpc::InsecureChannelCredentials(),
                                         arguments);
    stub_ = v1::Planner::NewStub(channel_);
  }
  void SetUp() override { start(); }

  v1::Skill fit() {
    grpc::ClientContext context;
    context.set_deadline(in(30));
    v1::Skill skill;
    const grpc::Status status = stub_->FitSkill(&context, example_fit_request(), &skill);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return skill;
  }

  grpc::Status call_plan(const v1::PlanRequest& request, v1::SearchPlan* reply,
                         double deadline = 30) {
    grpc::ClientContext context;
    context.set_deadline(in(deadline));
    return stub_->PlanSearch(&context, request, reply);
  }

  v1::PlanRequest tshix_request(const v1::Skill& skill, int samples, std::uint64_t seed) {
    v1::PlanRequest request;
    *request.mutable_skill() = skill;
    request.mutable_options()->mutable_tshix()->set_samples(static_cast<std::uint32_t>(samples));
    request.mutable_options()->set_seed(seed);
    return request;
  }

  std::unique_ptr<server::PlannerServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Planner::Stub> stub_;
};

TEST_F(PlannerServiceTest, FitPlanAndScoreRoundTrip) {
  const v1::Skill skill = fit();
  EXPECT_EQ(skill.id(), convert::skill_content_id(skill));
  EXPECT_EQ(skill.motion_size(), 2);

  v1::SearchPlan plan;
  ASSERT_TRUE(call_plan(tshix_request(skill, 300, 5), &plan).ok());
  EXPECT_EQ(plan.skill_id(), skill.id());
  EXPECT_EQ(plan.planner(), "tshix");
  EXPECT_GT(plan.t_size(), 100);

  // The same bytes as in-process planning.
  const learn::Skill core_skill = convert::from_proto(skill, "skill");
  const plan::PlanRequest core_request =
      convert::from_proto(tshix_request(skill, 300, 5).options(), "options");
  EXPECT_EQ(convert::to_proto(plan::make_plan(core_skill, core_request)).SerializeAsString(),
            plan.SerializeAsString());

  v1::ScoreRequest score;
  *score.mutable_skill() = skill;
  *score.mutable_plan() = plan;
  v1::ScoreReply reply;
  grpc::ClientContext context;
  ASSERT_TRUE(stub_->ScorePlan(&context, score, &reply).ok());
  EXPECT_DOUBLE_EQ(reply.ergodic_metric(), plan.statistics().ergodic_metric());
  EXPECT_EQ(reply.coefficients(), 10u);

  *score.mutable_demonstration() = example_fit_request().demonstrations(0);
  grpc::ClientContext demo_context;
  ASSERT_TRUE(stub_->ScorePlan(&demo_context, score, &reply).ok());
  EXPECT_GT(reply.ergodic_metric(), 0);
}

TEST_F(PlannerServiceTest, ErgodicPlansAreServedToo) {
  const v1::Skill skill = fit();
  v1::PlanRequest request;
  *request.mutable_skill() = skill;
  request.mutable_options()->mutable_ergodic()->set_algorithm(v1::ERGODIC_ALGORITHM_DIRECT);
  request.mutable_options()->mutable_ergodic()->set_iterations(20);
  v1::SearchPlan plan;
  ASSERT_TRUE(call_plan(request, &plan).ok());
  EXPECT_EQ(plan.planner(), "ergodic");
}

// A demonstration of `samples` samples: ~48 bytes each on the wire.
v1::Demonstration long_demonstration(int samples) {
  v1::Demonstration demo;
  demo.set_name("long");
  for (const char* c : {"x", "y", "fx", "fy"}) demo.add_channels(c);
  for (int i = 0; i < samples; ++i) {
    v1::DemonstrationSample* s = demo.add_samples();
    s->set_t(0.001 * i);
    const double phase = 0.0005 * i;
    for (double v : {0.01 * std::sin(phase), 0.01 * std::sin(1.3 * phase), -std::cos(phase),
                     -std::sin(phase)}) {
      s->add_values(v);
    }
  }
  return demo;
}

TEST_F(PlannerServiceTest, StreamsDemonstrationsLargerThanTheMessageLimit) {
  server::ServerOptions options;
  options.max_message_bytes = 4 << 20;  // gRPC's usual default
  start(options);
  const v1::Demonstration demo = long_demonstration(150000);
  ASSERT_GT(demo.ByteSizeLong(), 5u << 20);

  // Unary: too big.
  v1::FitSkillRequest request = example_fit_request();
  *request.add_demonstrations() = demo;
  {
    grpc::ClientContext context;
    v1::Skill skill;
    EXPECT_EQ(stub_->FitSkill(&context, request, &skill).error_code(),
              grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  // Streamed in chunks: fine.
  grpc::ClientContext context;
  context.set_deadline(in(60));
  v1::Skill skill;
  auto writer = stub_->UploadDemonstrations(&context, &skill);
  for (int d = 0; d < request.demonstrations_size(); ++d) {
    const v1::Demonstration& source = request.demonstrations(d);
    for (int begin = 0; begin < source.samples_size(); begin += 10000) {
      v1::DemonstrationChunk chunk;
      if (d == 0 && begin == 0) *chunk.mutable_options() = request.options();
      chunk.set_demonstration(static_cast<std::uint32_t>(d));
      if (begin == 0) {
        chunk.set_name(source.name());
        *chunk.mutable_channels() = source.channels();
      }
      for (int i = begin; i < std::min(source.samples_size(), begin + 10000); ++i)
        *chunk.add_samples() = source.samples(i);
      ASSERT_TRUE(writer->Write(chunk));
    }
  }
  writer->WritesDone();
  const grpc::Status status = writer->Finish();
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(skill.provenance().demonstrations_size(), 4);
  EXPECT_EQ(skill.provenance().demonstrations(3).samples(), 150000u);
}

struct Failure {
  grpc::StatusCode code;
  std::string message;
};

TEST_F(PlannerServiceTest, EveryValidationErrorNamesItsFieldWithTheRightCode) {
  const v1::Skill skill = fit();
  auto fit_failure = [&](const v1::FitSkillRequest& request) {
    grpc::ClientContext context;
    v1::Skill reply;
    const grpc::Status s = stub_->FitSkill(&context, request, &reply);
    return Failure{s.error_code(), s.error_message()};
  };
  auto plan_failure = [&](const v1::PlanRequest& request) {
    v1::SearchPlan reply;
    const grpc::Status s = call_plan(request, &reply);
    return Failure{s.error_code(), s.error_message()};
  };

  v1::FitSkillRequest bad_time = example_fit_request();
  bad_time.mutable_demonstrations(1)->mutable_samples(40)->set_t(
      bad_time.demonstrations(1).samples(39).t());
  v1::FitSkillRequest no_motion = example_fit_request();
  no_motion.mutable_options()->clear_motion();
  v1::FitSkillRequest bad_channel = example_fit_request();
  bad_channel.mutable_options()->set_motion(1, "q");
  v1::FitSkillRequest missing_column = example_fit_request();
  missing_column.mutable_options()->add_motion("rz");

  const std::vector<std::pair<Failure, Failure>> cases = {
      {fit_failure(bad_time),
       {grpc::StatusCode::INVALID_ARGUMENT,
        "demonstrations[1].samples[40].t: duplicate timestamp"}},
      {fit_failure(no_motion),
       {grpc::StatusCode::INVALID_ARGUMENT, "options.motion: at least one motion coordinate"}},
      {fit_failure(bad_channel),
       {grpc::StatusCode::INVALID_ARGUMENT, "options.motion[1]: 'q' is not a pose coordinate"}},
      {fit_failure(missing_column),
       {grpc::StatusCode::INVALID_ARGUMENT, "demonstrations[0].channels: no channel 'rz'"}},
      {plan_failure(tshix_request(skill, 1, 0)),
       {grpc::StatusCode::INVALID_ARGUMENT, "options.tshix.samples: 1 is too few"}},
      {plan_failure(tshix_request(skill, 30000, 0)),
       {grpc::StatusCode::RESOURCE_EXHAUSTED, "options.tshix.samples: 30000 is above the limit"}},
  };
  for (const auto& [actual, expected] : cases) {
    EXPECT_EQ(actual.code, expected.code) << actual.message;
    EXPECT_THAT(actual.message, StartsWith(expected.message));
  }

  v1::PlanRequest no_skill = tshix_request(skill, 100, 0);
  no_skill.clear_skill();
  EXPECT_THAT(plan_failure(no_skill).message, StartsWith("skill: is missing"));
  v1::PlanRequest edited = tshix_request(skill, 100, 0);
  edited.mutable_skill()->set_rotation_length_scale(0.5);
  EXPECT_THAT(plan_failure(edited).message, StartsWith("skill.id: "));
  v1::PlanRequest asymmetric = tshix_request(skill, 100, 0);
  asymmetric.mutable_skill()->clear_id();
  asymmetric.mutable_skill()
      ->mutable_exploration()
      ->mutable_mixture()
      ->mutable_components(0)
      ->set_covariance(1, 1);
  EXPECT_THAT(plan_failure(asymmetric).message,
              StartsWith("skill.exploration.mixture.components[0].covariance: is not symmetric"));
  v1::PlanRequest bad_period = tshix_request(skill, 100, 0);
  bad_period.mutable_options()->mutable_timing()->set_period(5);
  EXPECT_THAT(plan_failure(bad_period).message,
              StartsWith("options.timing.period: must be between"));
  v1::PlanRequest bad_start = tshix_request(skill, 100, 0);
  bad_start.mutable_options()->add_start(std::nan(""));
  EXPECT_THAT(plan_failure(bad_start).message,
              StartsWith("options.start[0]: must be a finite number"));
  // A density to search instead of the skill's: its mass, its size, its dimension.
  v1::PlanRequest grid = tshix_request(skill, 100, 0);
  v1::DensityGrid* g = grid.mutable_options()->mutable_density()->mutable_grid();
  for (int i = 0; i < 2; ++i) g->add_lower(-0.01), g->add_upper(0.01), g->add_cells(2);
  for (int i = 0; i < 4; ++i) g->add_mass(0.25);
  v1::SearchPlan grid_plan;
  EXPECT_TRUE(call_plan(grid, &grid_plan).ok());
  EXPECT_EQ(grid_plan.options().density().grid().mass_size(), 4);  // the plan says what it searched
  g->set_mass(3, 0.5);
  EXPECT_THAT(plan_failure(grid).message, StartsWith("options.density.grid.mass: sums to 1.25"));
  g->set_cells(0, 200);
  g->set_cells(1, 200);
  EXPECT_EQ(plan_failure(grid).code, grpc::StatusCode::RESOURCE_EXHAUSTED);
  v1::PlanRequest mixture = tshix_request(skill, 100, 0);
  v1::GaussianComponent* c =
      mixture.mutable_options()->mutable_density()->mutable_mixture()->add_components();
  c->set_weight(1);
  c->add_mean(0);
  c->add_covariance(1e-4);
  EXPECT_THAT(plan_failure(mixture).message,
              StartsWith("options.density.mixture.components[0].mean: has 1 coordinates"));

  // Score without a trajectory; upload without options.
  v1::ScoreRequest score;
  *score.mutable_skill() = skill;
  grpc::ClientContext score_context;
  v1::ScoreReply score_reply;
  const grpc::Status score_status = stub_->ScorePlan(&score_context, score, &score_reply);
  EXPECT_EQ(score_status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(score_status.error_message(), StartsWith("trajectory: is missing"));
  grpc::ClientContext upload_context;
  v1::Skill uploaded;
  auto writer = stub_->UploadDemonstrations(&upload_context, &uploaded);
  v1::DemonstrationChunk chunk;
  chunk.set_name("no options");
  writer->Write(chunk);
  writer->WritesDone();
  const grpc::Status upload_status = writer->Finish();
  EXPECT_EQ(upload_status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(upload_status.error_message(),
              StartsWith("chunks[0].options: the first chunk must carry"));
}

// RefineSkill over gRPC: a new version with its lineage; bad evidence names its field.
// Each documented limit (ServiceLimits, the planner core's waypoints) is RESOURCE_EXHAUSTED
// naming the field and the limit; the message size limit has its own test above.
TEST_F(PlannerServiceTest, EveryRequestLimitIsResourceExhaustedNamingTheLimit) {
  server::ServerOptions options;
  options.limits.max_demonstrations = 2;
  options.limits.max_samples = 5000;
  start(options);
  auto fit_status = [&](const v1::FitSkillRequest& request) {
    grpc::ClientContext context;
    context.set_deadline(in(30));
    v1::Skill reply;
    return stub_->FitSkill(&context, request, &reply);
  };
  const v1::FitSkillRequest three = example_fit_request();  // 3 demonstrations
  grpc::Status status = fit_status(three);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(), StartsWith("demonstrations: 3 are above the limit of 2"));
  v1::FitSkillRequest long_two = three;
  long_two.mutable_demonstrations()->RemoveLast();
  *long_two.mutable_demonstrations(1) = long_demonstration(6000);
  status = fit_status(long_two);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(), HasSubstr("samples in all are above the limit of 5000"));

  // Plan length: 0.1 ms waypoints over 200 s would be two million of them.
  start();
  v1::PlanRequest request = tshix_request(fit(), 100, 0);
  request.mutable_options()->mutable_timing()->set_period(1e-4);
  request.mutable_options()->mutable_timing()->set_duration(200);
  v1::SearchPlan plan;
  status = call_plan(request, &plan);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(), HasSubstr("above the limit of 1000000"));
}

// gRPC 1.51 cannot cap connections, so each is bounded instead: one that never completes its
// HTTP/2 start within the handshake timeout is closed. Many such (silent, or sending the
// preface a byte at a time) do not keep planning calls from getting through.
TEST_F(PlannerServiceTest, IdleAndSlowConnectionsAreClosedAndPlanningGetsThrough) {
  server::ServerOptions options;
  options.threads = 4;
  options.handshake_timeout_ms = 1000;
  start(options);
  const v1::Skill skill = fit();
  constexpr int kConnections = 200;
  std::vector<int> sockets;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(server_->port()));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  for (int i = 0; i < kConnections; ++i) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
    sockets.push_back(fd);
  }
  // Half of them start the HTTP/2 preface and stall, a byte every 100 ms.
  std::atomic<bool> stop{false};
  std::thread slow([&] {
    const char preface[] = "PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n";
    for (std::size_t byte = 0; byte < 8 && !stop; ++byte) {
      for (int i = 0; i < kConnections; i += 2) send(sockets[i], preface + byte, 1, MSG_NOSIGNAL);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  std::vector<std::future<grpc::Status>> calls;  // fewer than the handler threads
  for (int i = 0; i < 3; ++i) {
    calls.push_back(std::async(std::launch::async, [&, i] {
      v1::SearchPlan plan;
      return call_plan(tshix_request(skill, 100, static_cast<std::uint64_t>(i)), &plan, 20);
    }));
  }
  for (auto& call : calls) {
    const grpc::Status status = call.get();
    EXPECT_TRUE(status.ok()) << status.error_message();
  }
  stop = true;
  slow.join();
  const auto closed_by_server = [&] {
    int closed = 0;
    for (int fd : sockets) {
      char byte;
      const ssize_t n = recv(fd, &byte, 1, MSG_DONTWAIT);
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK)) ++closed;
    }
    return closed == kConnections;
  };
  EXPECT_TRUE(testing::eventually(closed_by_server, std::chrono::seconds(10),
                                  "every stalled connection closed by the server"));
  for (int fd : sockets) close(fd);
}

TEST_F(PlannerServiceTest, ABoundedCallGetsThePlanAndEndsOnAPeerThatNeverSpeaks) {
  const v1::Skill skill = fit();
  const v1::PlanRequest request = tshix_request(skill, 100, 3);
  v1::SearchPlan direct, bounded;
  ASSERT_TRUE(call_plan(request, &direct).ok());
  const grpc::Status served = rpc::bounded_call(
      30.0, request, &bounded, [&](auto* context, auto* req, auto* rep, auto done) {
        stub_->async()->PlanSearch(context, req, rep, std::move(done));
      });
  ASSERT_TRUE(served.ok()) << served.error_message();
  EXPECT_EQ(bounded.SerializeAsString(), direct.SerializeAsString());

  // A listener that completes the TCP handshake and then says nothing, as a peer that froze.
  const int mute = socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(mute, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(mute, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(listen(mute, 4), 0);
  socklen_t length = sizeof address;
  ASSERT_EQ(getsockname(mute, reinterpret_cast<sockaddr*>(&address), &length), 0);
  auto frozen = v1::Planner::NewStub(grpc::CreateChannel(
      "127.0.0.1:" + std::to_string(ntohs(address.sin_port)), grpc::InsecureChannelCredentials()));
  v1::SearchPlan none;
  const grpc::Status status =
      rpc::bounded_call(0.3, request, &none, [&](auto* context, auto* req, auto* rep, auto done) {
        frozen->async()->PlanSearch(context, req, rep, std::move(done));
      });
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  EXPECT_EQ(none.t_size(), 0);
  close(mute);
}

// A channel opened for one bounded call and dropped as soon as it returns, as seek-agent does
// for its first skill version: the call's state, which holds the channel, is destroyed on the
// caller's thread, never on gRPC's. (A fleet experiment's agent once aborted with "ref_counted.h:
// assertion failed: prior > 0" while the callback owned it; 5 x 200 calls here did not
// reproduce that, so this checks the path, not the race.)
TEST_F(PlannerServiceTest, ABoundedCallOnAChannelDroppedAtOnceEndsCleanly) {
  v1::ScoreRequest request;
  *request.mutable_skill() = fit();
  for (int i = 0; i < 200; ++i) {
    auto channel = grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials());
    auto stub = v1::Planner::NewStub(channel);
    channel.reset();  // the stub and the call hold it now
    v1::ScoreReply reply;
    const grpc::Status status = rpc::bounded_call(
        30.0, request, &reply, [&](auto* context, auto* req, auto* rep, auto done) {
          stub->async()->ScorePlan(context, req, rep, std::move(done));
        });
    ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << i;  // no trajectory
  }
}

TEST_F(PlannerServiceTest, RefinesASkillFromFoundPositions) {
  const v1::Skill skill = fit();
  v1::RefineRequest request;
  *request.mutable_skill() = skill;
  request.mutable_options()->set_family("peg");
  for (int i = 0; i < 5; ++i) {
    v1::TrialRecord* r = request.add_outcomes();
    r->set_trial_id("r/1/" + std::to_string(i));
    r->set_success(i != 2);
    r->set_finished_at(100 + i);
    if (i != 2) {
      r->add_found_position(0.004 + 0.0005 * i);
      r->add_found_position(-0.003);
    }
  }
  v1::Skill refined;
  {
    grpc::ClientContext context;
    context.set_deadline(in(30));
    const grpc::Status status = stub_->RefineSkill(&context, request, &refined);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }
  EXPECT_EQ(refined.id(), convert::skill_content_id(refined));
  EXPECT_NE(refined.id(), skill.id());
  EXPECT_EQ(refined.lineage().family(), "peg");
  EXPECT_EQ(refined.lineage().generation(), 1u);
  EXPECT_EQ(refined.lineage().parent_id(), skill.id());
  EXPECT_EQ(refined.lineage().evidence().outcomes(), 5u);
  EXPECT_EQ(refined.lineage().evidence().found_positions(), 4u);
  // Deterministic: the same evidence gives the same version.
  {
    grpc::ClientContext context;
    v1::Skill again;
    ASSERT_TRUE(stub_->RefineSkill(&context, request, &again).ok());
    EXPECT_EQ(again.SerializeAsString(), refined.SerializeAsString());
  }
  // A plan of the new version runs as any other.
  v1::SearchPlan plan;
  EXPECT_TRUE(call_plan(tshix_request(refined, 100, 1), &plan).ok());

  request.mutable_outcomes(1)->add_found_position(0.0);  // three values for x, y
  grpc::ClientContext context;
  const grpc::Status status = stub_->RefineSkill(&context, request, &refined);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("outcomes[1].found_position"));
}

// Misses over gRPC: a trial that ran its plan out is regenerated from its version, options and
// seed, and where that plan passed is evidence of where the hole is not; one whose plan cannot
// be regenerated is refused, naming its field.
TEST_F(PlannerServiceTest, RefinesWithMissesRegeneratedFromTheirPlans) {
  const v1::Skill skill = fit();
  v1::SearchPlan plan;
  ASSERT_TRUE(call_plan(tshix_request(skill, 100, 7), &plan).ok());
  v1::RefineRequest request;
  *request.mutable_skill() = skill;
  for (int i = 0; i < 3; ++i) {
    v1::TrialRecord* miss = request.add_outcomes();
    miss->set_trial_id("r/1/" + std::to_string(i));
    miss->set_outcome("plan exhausted");
    miss->set_finished_at(100 + i);
    miss->set_skill_id(skill.id());
    *miss->mutable_options() = plan.options();
    miss->set_seed(7);
    miss->add_plan_ids(plan.id());
    miss->set_plans(1);
    miss->set_plan_progress(plan.statistics().duration());
  }
  auto refine = [&](const v1::RefineRequest& r, v1::Skill* out) {
    grpc::ClientContext context;
    context.set_deadline(in(60));
    return stub_->RefineSkill(&context, r, out);
  };
  v1::Skill found_only, with_misses;
  ASSERT_TRUE(refine(request, &found_only).ok());
  EXPECT_EQ(found_only.lineage().evidence().misses(), 0u);
  // A catch within 1 mm of the path, 0.9 on it.
  v1::DetectionTable* d = request.mutable_options()->mutable_detection();
  d->add_offsets(0);
  d->add_offsets(0.001);
  d->add_speeds(0.01);
  d->add_probability(0.9);
  d->add_probability(0);
  const grpc::Status status = refine(request, &with_misses);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(with_misses.lineage().evidence().misses(), 3u);
  EXPECT_EQ(with_misses.lineage().evidence().outcomes(), 3u);
  // The plans searched the prior's centre and missed: the belief moves out of it, so it widens.
  const learn::Skill a = convert::from_proto(found_only, "a");
  const learn::Skill b = convert::from_proto(with_misses, "b");
  EXPECT_GT(b.exploration.mixture.covariance().determinant(),
            1.1 * a.exploration.mixture.covariance().determinant());

  auto refused = [&](v1::RefineRequest bad, const std::string& field) {
    v1::Skill out;
    const grpc::Status s = refine(bad, &out);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << field;
    EXPECT_THAT(s.error_message(), HasSubstr(field));
  };
  v1::RefineRequest bad = request;
  bad.mutable_outcomes(1)->set_plan_ids(0, "0123456789abcdef");
  refused(bad, "outcomes[1].plan_ids[0]");
  bad = request;
  bad.mutable_outcomes(2)->set_skill_id("another-version");
  refused(bad, "outcomes[2].skill_id");
  bad = request;
  bad.mutable_options()->mutable_detection()->add_probability(0.5);
  refused(bad, "options.detection.probability");
}

TEST_F(PlannerServiceTest, ALongErgodicPlanStopsAtItsDeadline) {
  const v1::Skill skill = fit();
  v1::PlanRequest request;
  *request.mutable_skill() = skill;
  request.mutable_options()->mutable_ergodic()->set_algorithm(v1::ERGODIC_ALGORITHM_PTO);
  request.mutable_options()->mutable_ergodic()->set_iterations(100000);
  request.mutable_options()->mutable_ergodic()->set_steps(5000);
  const auto started = std::chrono::steady_clock::now();
  v1::SearchPlan reply;
  const grpc::Status status = call_plan(request, &reply, 0.5);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_LT(seconds, 5.0);
  // The server is free again at once.
  v1::SearchPlan next;
  EXPECT_TRUE(call_plan(tshix_request(skill, 100, 1), &next).ok());
}

TEST_F(PlannerServiceTest, HealthGoesNotServingOnShutdownWhileInFlightCallsFinish) {
  const v1::Skill skill = fit();
  auto health = grpc::health::v1::Health::NewStub(channel_);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(server::kPlannerServiceName);
  grpc::ClientContext watch_context;
  auto watch = health->Watch(&watch_context, request);
  grpc::health::v1::HealthCheckResponse response;
  ASSERT_TRUE(watch->Read(&response));
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);

  // A call in flight, then shutdown with a grace period.
  v1::PlanRequest slow;
  *slow.mutable_skill() = skill;
  // Long enough to be in flight when shutdown begins (the test waits for it to start), short
  // enough to finish within the grace period under AddressSanitizer too.
  slow.mutable_options()->mutable_ergodic()->set_iterations(300);
  const double started = server_->metrics().started("PlanSearch");
  auto in_flight = std::async(std::launch::async, [&] {
    v1::SearchPlan reply;
    return call_plan(slow, &reply).error_code();
  });
  ASSERT_TRUE(
      testing::eventually([&] { return server_->metrics().started("PlanSearch") > started; },
                          std::chrono::seconds(10), "the slow call in flight"));
  std::thread stopper([&] { server_->shutdown(std::chrono::seconds(60)); });
  ASSERT_TRUE(watch->Read(&response));
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::NOT_SERVING);
  watch_context.TryCancel();  // the watch is a call in flight too
  EXPECT_EQ(in_flight.get(), grpc::StatusCode::OK);
  stopper.join();
  // After shutdown, nothing is served.
  v1::SearchPlan reply;
  EXPECT_EQ(call_plan(tshix_request(skill, 100, 1), &reply, 2).error_code(),
            grpc::StatusCode::UNAVAILABLE);
}

TEST_F(PlannerServiceTest, ManyClientsAtOnceGetTheSameAnswersAsOneAtATime) {
  const v1::Skill skill = fit();
  std::vector<std::string> sequential;
  for (int seed = 0; seed < 24; ++seed) {
    v1::SearchPlan reply;
    ASSERT_TRUE(
        call_plan(tshix_request(skill, 200, static_cast<std::uint64_t>(seed)), &reply).ok());
    sequential.push_back(reply.SerializeAsString());
  }
  std::vector<std::future<std::string>> concurrent;
  for (int seed = 0; seed < 24; ++seed) {
    concurrent.push_back(std::async(std::launch::async, [&, seed] {
      auto stub = v1::Planner::NewStub(
          grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
      grpc::ClientContext context;
      context.set_deadline(in(60));
      v1::SearchPlan reply;
      const grpc::Status status = stub->PlanSearch(
          &context, tshix_request(skill, 200, static_cast<std::uint64_t>(seed)), &reply);
      return status.ok() ? reply.SerializeAsString() : "error: " + status.error_message();
    }));
  }
  for (int seed = 0; seed < 24; ++seed)
    EXPECT_EQ(concurrent[static_cast<size_t>(seed)].get(), sequential[static_cast<size_t>(seed)]);
}

// ---- TLS, with certificates made for this test ----

TEST(PlannerServiceTls, RoundTripsOverTlsAndRequiresClientCertificatesForMtls) {
  const std::string dir = testing::scratch_directory("PlannerServiceTls");
  ASSERT_EQ(testing::make_tls_certificates(dir), "");
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.tls_certificate_pem = read_file(dir + "/server.pem");
  options.tls_private_key_pem = read_file(dir + "/server.key");
  options.tls_client_ca_pem = read_file(dir + "/ca.pem");
  server::PlannerServer server(options);

  auto call = [&](bool with_client_certificate) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = read_file(dir + "/ca.pem");
    if (with_client_certificate) {
      ssl.pem_cert_chain = read_file(dir + "/client.pem");
      ssl.pem_private_key = read_file(dir + "/client.key");
    }
    auto stub =
        v1::Planner::NewStub(grpc::CreateChannel(server.address(), grpc::SslCredentials(ssl)));
    grpc::ClientContext context;
    context.set_deadline(in(10));
    v1::Skill skill;
    return stub->FitSkill(&context, example_fit_request(), &skill);
  };
  const grpc::Status with = call(true);
  EXPECT_TRUE(with.ok()) << with.error_message();
  EXPECT_FALSE(call(false).ok());
  // Plaintext to a TLS port fails too.
  auto plain = v1::Planner::NewStub(
      grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(in(5));
  v1::Skill skill;
  EXPECT_FALSE(plain->FitSkill(&context, example_fit_request(), &skill).ok());
}

}  // namespace
}  // namespace seek
