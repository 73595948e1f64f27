// The DDS layer against real Cyclone DDS on loopback: every type survives a round trip, the
// QoS does what the design says (late joiners get outcomes, state keeps the newest), fleets
// are isolated by partition, and the agent's publisher republishes until acknowledged.

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "robot_agent/agent/telemetry_publisher.h"
#include "services/base/error.h"
#include "services/records/journal.h"
#include "services/telemetry/dds.h"
#include "services/telemetry/outcome.h"
#include "tests/support/dds_config.h"
#include "tests/support/eventually.h"
#include "tests/support/process.h"

namespace seek::telemetry {
namespace {

using namespace std::chrono_literals;

FleetSettings fleet(const std::string& config, const std::string& name = "test") {
  FleetSettings f;
  f.domain = 7;
  f.fleet = name;
  f.config = config;
  return f;
}

// Polls `reader` until `want` samples arrived or 5 s passed.
template <class T, class Visit>
int take_until(Reader<T>& reader, int want, Visit&& visit,
               std::chrono::milliseconds patience = 5000ms) {
  int got = 0;
  const auto end = std::chrono::steady_clock::now() + patience;
  while (got < want && std::chrono::steady_clock::now() < end) {
    got += reader.take(visit);
    std::this_thread::sleep_for(5ms);
  }
  return got;
}

template <class E>
::testing::AssertionResult await_match(const E& entity) {
  return testing::eventually([&] { return entity.matched() > 0; }, 5s,
                             "a matching reader or writer", 5ms);
}

v1::TrialRecord full_record(int trial) {
  v1::TrialRecord r;
  r.set_trial_id("robot-7/42/" + std::to_string(trial));
  r.set_robot_id("robot-7");
  r.set_campaign(42);
  r.set_trial(static_cast<std::uint32_t>(trial));
  r.set_skill_id("sha256:abc");
  r.add_plan_ids("plan-1");
  r.add_plan_ids("plan-3");
  r.set_planner("tshix");
  r.mutable_options()->mutable_tshix()->set_samples(300);
  r.mutable_options()->set_seed(99);
  r.set_seed(99);
  for (double v : {0.01, -0.02, 0.3, 0.05}) r.add_start_pose(v);
  r.set_success(true);
  r.set_outcome("success");
  r.set_time_to_success(12.5);
  r.set_duration(12.8);
  r.set_path_covered(0.4);
  r.set_max_force(38.2);
  r.set_plans(2);
  r.mutable_timing()->set_cycles(12800);
  r.mutable_timing()->set_missed(3);
  r.mutable_timing()->set_latency_p50_us(20.5);
  r.mutable_timing()->set_latency_p99_us(40.5);
  r.mutable_timing()->set_latency_p999_us(80.5);
  r.mutable_timing()->set_latency_max_us(120.5);
  r.set_started_at(1.7e9);
  r.set_finished_at(1.7e9 + 13);
  r.set_agent_version("0.1.0");
  r.set_label("table1/tshix-300");
  r.set_contact_height(-0.0004);
  for (double v : {0.003, -0.001, 0.0, 0.02}) r.add_found_position(v);
  r.set_plan_progress(7.5);
  r.set_skill_family("peg-a");
  r.set_controller_error("answers lost for longer than extrapolation bridges");
  r.mutable_timing()->set_dropped(2);
  r.mutable_timing()->set_stale(1);
  r.set_reflex_triggers(2);
  for (bool seated : {false, true}) {
    v1::ReflexTrigger* t = r.add_triggers();
    t->set_time(seated ? 9.25 : 3.125);
    t->set_depth(0.00021);
    t->set_seated(seated);
    for (double v : {0.0031, -0.0012}) t->add_position(v);
  }
  v1::SkillRefusal* refused = r.add_skill_refusals();
  refused->set_family("peg");
  refused->set_version(3);
  refused->set_skill_id("0123456789abcdef");
  refused->set_reason("skill: signature: revoked signer: registry's certificate is on the CRL");
  for (double v : {0.25, -1.5, -4.75, 0.002}) r.add_tare(v);
  v1::PlanRefusal* plan_refusal = r.mutable_plan_refusal();
  plan_refusal->set_plan(1);
  plan_refusal->set_waypoint(167);
  plan_refusal->set_limit("envelope.x_max");
  plan_refusal->set_value(0.3125);
  plan_refusal->set_bound(0.3);
  return r;
}

// The round trip below proves something only if the record it sends sets every field.
TEST(Telemetry, TheRoundTripRecordSetsEveryField) {
  const v1::TrialRecord r = full_record(1);
  const google::protobuf::Reflection* reflection = r.GetReflection();
  const google::protobuf::Descriptor* descriptor = r.GetDescriptor();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const google::protobuf::FieldDescriptor* field = descriptor->field(i);
    const bool set =
        field->is_repeated() ? reflection->FieldSize(r, field) > 0 : reflection->HasField(r, field);
    EXPECT_TRUE(set) << "full_record leaves TrialRecord." << field->name() << " unset";
  }
  const v1::LoopTiming& t = r.timing();
  for (int i = 0; i < t.GetDescriptor()->field_count(); ++i) {
    EXPECT_TRUE(t.GetReflection()->HasField(t, t.GetDescriptor()->field(i)))
        << "full_record leaves LoopTiming." << t.GetDescriptor()->field(i)->name() << " unset";
  }
}

TEST(Telemetry, AnOutcomeSurvivesTheRoundTripFieldForField) {
  const std::string config = testing::dds_test_config();
  Participant agent(fleet(config)), aggregator(fleet(config));
  Writer<seek_telemetry_TrialOutcome> writer(agent);
  Reader<seek_telemetry_TrialOutcome> reader(aggregator);
  ASSERT_TRUE(await_match(writer));
  const v1::TrialRecord sent = full_record(1);
  OutcomeSample sample(sent, 123.0);
  writer.write(sample.sample());
  v1::TrialRecord received;
  double published_at = 0;
  ASSERT_EQ(take_until(reader, 1,
                       [&](const seek_telemetry_TrialOutcome& s) {
                         received = to_record(s);
                         published_at = s.published_at;
                       }),
            1);
  std::string diff;
  google::protobuf::util::MessageDifferencer differ;
  differ.ReportDifferencesToString(&diff);
  EXPECT_TRUE(differ.Compare(sent, received)) << diff;
  EXPECT_EQ(published_at, 123.0);
}

void expect_refused(const seek_telemetry_TrialOutcome& sample, const std::string& field) {
  try {
    to_record(sample);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot-7/42/2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Telemetry, BytesThatAreNoRecordAreAnInputErrorNamingTheTrial) {
  OutcomeSample sample(full_record(2));
  seek_telemetry_TrialOutcome broken = sample.sample();
  unsigned char garbage[] = {0xff, 0xff, 0xff, 0xff};
  broken.record._buffer = garbage;
  broken.record._length = broken.record._maximum = sizeof garbage;
  expect_refused(broken, "not a serialised seek.v1.TrialRecord");
}

TEST(Telemetry, ARecordUnderAnotherTrialsKeyIsAnInputError) {
  OutcomeSample sample(full_record(3));
  seek_telemetry_TrialOutcome relabelled = sample.sample();
  char key[] = "robot-7/42/2";
  relabelled.trial_id = key;
  expect_refused(relabelled, "record.trial_id");
}

TEST(Telemetry, StateAckAndStatusSurviveTheRoundTrip) {
  const std::string config = testing::dds_test_config();
  Participant a(fleet(config)), b(fleet(config));
  Writer<seek_telemetry_RobotState> state_writer(a);
  Writer<seek_telemetry_OutcomeAck> ack_writer(a);
  Writer<seek_telemetry_AgentStatus> status_writer(a);
  Reader<seek_telemetry_RobotState> state_reader(b);
  Reader<seek_telemetry_OutcomeAck> ack_reader(b);
  Reader<seek_telemetry_AgentStatus> status_reader(b);
  ASSERT_TRUE(await_match(state_writer));
  ASSERT_TRUE(await_match(ack_writer));
  ASSERT_TRUE(await_match(status_writer));

  char robot[] = "robot-7", command[] = "command", perfect[] = "perfect", running[] = "running",
       trial[] = "robot-7/42/3", version[] = "0.1.0", fleet_name[] = "test", aggregator[] = "agg-1";
  seek_telemetry_RobotState state{};
  state.robot_id = robot;
  state.time = 5.5;
  for (int i = 0; i < 4; ++i) {
    state.pose[i] = 0.1 * i;
    state.setpoint[i] = 0.2 * i;
    state.wrench[i] = -1.0 * i;
  }
  state.fri_state = command;
  state.fri_quality = perfect;
  state.phase = running;
  state.current_trial = trial;
  state.latency_max_us = 55;
  state.cycles = 1000;
  state.missed = 2;
  // Best effort can lose the first sample before discovery settles: repeat until one arrives.
  bool state_seen = false;
  const auto write_and_take = [&] {
    state_writer.write(state);
    state_reader.take([&](const seek_telemetry_RobotState& s) {
      state_seen = true;
      EXPECT_STREQ(s.robot_id, "robot-7");
      EXPECT_EQ(s.time, 5.5);
      for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(s.pose[k], 0.1 * k);
        EXPECT_EQ(s.setpoint[k], 0.2 * k);
        EXPECT_EQ(s.wrench[k], -1.0 * k);
      }
      EXPECT_STREQ(s.fri_state, "command");
      EXPECT_STREQ(s.fri_quality, "perfect");
      EXPECT_STREQ(s.phase, "running");
      EXPECT_STREQ(s.current_trial, "robot-7/42/3");
      EXPECT_EQ(s.latency_max_us, 55);
      EXPECT_EQ(s.cycles, 1000u);
      EXPECT_EQ(s.missed, 2u);
    });
    return state_seen;
  };
  EXPECT_TRUE(testing::eventually(write_and_take, 5s, "a state sample", 5ms));

  seek_telemetry_OutcomeAck ack{};
  ack.trial_id = trial;
  ack.aggregator_id = aggregator;
  ack_writer.write(ack);
  EXPECT_EQ(take_until(ack_reader, 1,
                       [](const seek_telemetry_OutcomeAck& s) {
                         EXPECT_STREQ(s.trial_id, "robot-7/42/3");
                         EXPECT_STREQ(s.aggregator_id, "agg-1");
                       }),
            1);

  seek_telemetry_AgentStatus status{};
  status.robot_id = robot;
  status.agent_version = version;
  status.fleet = fleet_name;
  status.started_at = 1.0;
  status.time = 2.0;
  status.current_trial = trial;
  status.trials_done = 4;
  status.outcomes_unacknowledged = 1;
  status_writer.write(status);
  EXPECT_EQ(take_until(status_reader, 1,
                       [](const seek_telemetry_AgentStatus& s) {
                         EXPECT_STREQ(s.robot_id, "robot-7");
                         EXPECT_STREQ(s.agent_version, "0.1.0");
                         EXPECT_STREQ(s.fleet, "test");
                         EXPECT_EQ(s.started_at, 1.0);
                         EXPECT_EQ(s.time, 2.0);
                         EXPECT_STREQ(s.current_trial, "robot-7/42/3");
                         EXPECT_EQ(s.trials_done, 4u);
                         EXPECT_EQ(s.outcomes_unacknowledged, 1u);
                       }),
            1);
}

TEST(Telemetry, ALateJoiningReaderGetsEveryEarlierOutcomeFromALiveWriter) {
  const std::string config = testing::dds_test_config();
  Participant agent(fleet(config));
  Writer<seek_telemetry_TrialOutcome> writer(agent);
  std::vector<std::unique_ptr<OutcomeSample>> samples;
  for (int i = 1; i <= 20; ++i) {
    samples.push_back(std::make_unique<OutcomeSample>(full_record(i)));
    writer.write(samples.back()->sample());
  }
  Participant aggregator(fleet(config));
  Reader<seek_telemetry_TrialOutcome> reader(aggregator);
  std::set<std::string> ids;
  take_until(reader, 20, [&](const seek_telemetry_TrialOutcome& s) { ids.insert(s.trial_id); });
  EXPECT_EQ(ids.size(), 20u);
}

TEST(Telemetry, StateKeepsOnlyTheNewestSamplePerRobot) {
  const std::string config = testing::dds_test_config();
  Participant a(fleet(config)), b(fleet(config));
  Writer<seek_telemetry_RobotState> writer(a);
  Reader<seek_telemetry_RobotState> reader(b);
  ASSERT_TRUE(await_match(writer));
  char robot[] = "robot-7", empty[] = "";
  seek_telemetry_RobotState state{};
  state.robot_id = robot;
  state.fri_state = state.fri_quality = state.phase = state.current_trial = empty;
  for (int i = 1; i <= 50; ++i) {
    state.time = i;
    writer.write(state);
  }
  // Whenever the reader looks, it holds one sample: the newest so far; at the end, the last.
  std::vector<double> times;
  ASSERT_TRUE(testing::eventually(
      [&] {
        int taken = 0;
        reader.take([&](const seek_telemetry_RobotState& s) {
          times.push_back(s.time);
          ++taken;
        });
        EXPECT_LE(taken, 1);
        return !times.empty() && times.back() == 50;
      },
      5s, "the newest state"));
  for (std::size_t i = 1; i < times.size(); ++i) EXPECT_GT(times[i], times[i - 1]);
}

TEST(Telemetry, FleetsInOneDomainDoNotSeeEachOther) {
  const std::string config = testing::dds_test_config();
  Participant lab_a(fleet(config, "lab-a")), lab_b(fleet(config, "lab-b")),
      also_a(fleet(config, "lab-a"));
  Writer<seek_telemetry_TrialOutcome> writer(lab_a);
  Reader<seek_telemetry_TrialOutcome> other_fleet(lab_b);
  Reader<seek_telemetry_TrialOutcome> same_fleet(also_a);
  OutcomeSample sample(full_record(1));
  ASSERT_TRUE(await_match(writer));
  writer.write(sample.sample());
  EXPECT_EQ(take_until(same_fleet, 1, [](const seek_telemetry_TrialOutcome&) {}), 1);
  EXPECT_EQ(take_until(
                other_fleet, 1, [](const seek_telemetry_TrialOutcome&) {}, 300ms),
            0);
  EXPECT_EQ(other_fleet.matched(), 0u);
}

TEST(Telemetry, ABadConfigurationIsAnInputErrorNamingIt) {
  FleetSettings f =
      fleet("<CycloneDDS><Domain><General><NoSuchElement/></General></Domain></CycloneDDS>");
  f.domain = 9;
  EXPECT_THROW(Participant p(f), InputError);
  f.config = "/nonexistent/cyclonedds.xml";
  try {
    Participant p(f);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cyclonedds.xml"), std::string::npos)
        << e.what();
  }
}

// The FRI thread's hand-off: a reader running beside the writer sees whole values, in order.
TEST(LatestValue, NeverTearsAndOnlyMovesForward) {
  struct Wide {
    double v[16];
  };
  agent::LatestValue<Wide> slot;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    Wide w{};
    for (int i = 1; i <= 200000; ++i) {
      for (double& x : w.v) x = i;
      slot.publish(w);
    }
    done = true;
  });
  double last = 0;
  long torn = 0, backwards = 0, taken = 0;
  Wide w{};
  while (true) {
    const bool finished = done;  // read before taking: a value published before `done` is seen
    if (!slot.take(w)) {
      if (finished) break;
      continue;
    }
    ++taken;
    for (double x : w.v) torn += x != w.v[0];
    backwards += w.v[0] < last;
    last = w.v[0];
  }
  writer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(backwards, 0);
  EXPECT_GT(taken, 0);
  EXPECT_EQ(last, 200000);
}

// The agent's publisher against a hand-made aggregator: it publishes the journal's outcomes,
// republishes until acknowledged, then records the acknowledgement and stops.
TEST(TelemetryPublisher, RepublishesUntilAcknowledgedAndRemembersAcknowledgements) {
  const std::string dir = testing::scratch_directory("TelemetryPublisher.Republish");
  const std::string journal_path = dir + "/agent.journal";
  {
    records::Journal journal(journal_path);
    for (int i = 1; i <= 3; ++i) {
      v1::JournalEntry e;
      *e.mutable_outcome() = full_record(i);
      journal.append(e);
    }
  }
  const std::string config = testing::dds_test_config();
  Participant aggregator(fleet(config));
  Reader<seek_telemetry_TrialOutcome> outcomes(aggregator);
  Writer<seek_telemetry_OutcomeAck> acks(aggregator);

  agent::TelemetrySettings settings;
  settings.fleet = fleet(config);
  settings.robot_id = "robot-7";
  settings.journal = journal_path;
  settings.republish_seconds = 0.2;
  std::vector<std::string> acknowledged;
  std::mutex mutex;
  settings.on_acknowledged = [&](const std::string& id, double) {
    std::lock_guard lock(mutex);
    acknowledged.push_back(id);
  };
  {
    agent::TelemetryPublisher publisher(settings);
    std::map<std::string, int> seen;
    // Unacknowledged, each outcome comes again and again.
    ASSERT_TRUE(testing::eventually(
        [&] {
          outcomes.take([&](const seek_telemetry_TrialOutcome& s) { ++seen[s.trial_id]; });
          return seen.size() == 3 &&
                 std::all_of(seen.begin(), seen.end(), [](auto& kv) { return kv.second >= 2; });
        },
        5s, "each of three outcomes published twice"));
    ASSERT_EQ(seen.size(), 3u);
    for (const auto& [id, n] : seen) EXPECT_GE(n, 2) << id;
    EXPECT_EQ(publisher.unacknowledged(), 3u);

    char id[] = "robot-7/42/2", name[] = "test-aggregator";
    seek_telemetry_OutcomeAck ack{};
    ack.trial_id = id;
    ack.aggregator_id = name;
    acks.write(ack);
    EXPECT_TRUE(testing::eventually([&] { return publisher.unacknowledged() == 2; }, 5s,
                                    "the acknowledgement applied"));
  }
  {
    std::lock_guard lock(mutex);
    EXPECT_EQ(acknowledged, std::vector<std::string>{"robot-7/42/2"});
  }
  std::ifstream ack_file(journal_path + ".acked");
  std::string line;
  ASSERT_TRUE(std::getline(ack_file, line));
  EXPECT_EQ(line, "robot-7/42/2");
  // A restarted publisher publishes only the two still unacknowledged.
  agent::TelemetryPublisher again(settings);
  EXPECT_EQ(again.unacknowledged(), 2u);
}

}  // namespace
}  // namespace seek::telemetry
