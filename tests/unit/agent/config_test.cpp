// seek-agent's configuration: the shipped example settles as written, and a bad telemetry or
// planner field is an InputError naming it.

#include "robot_agent/agent/config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "services/base/error.h"
#include "services/planner/convert/json.h"
#include "services/telemetry/fleet_credentials.h"
#include "services/telemetry/skill_signature.h"
#include "tests/support/fleet_pki.h"
#include "tests/support/process.h"

namespace seek::agent {
namespace {

v1::AgentConfig example() {
  v1::AgentConfig c = read_config(std::string(SEEK_SOURCE_DIR) + "/deploy/agent.example.json");
  c.set_skill(std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/skills/example_skill.json");
  return c;
}

std::string error_of(const v1::AgentConfig& c) {
  learn::Skill skill;
  try {
    settle(c, &skill);
  } catch (const InputError& e) {
    return e.where();
  }
  return "";
}

TEST(AgentConfig, TheShippedExampleSettlesAsWritten) {
  learn::Skill skill;
  const AgentSettings s = settle(example(), &skill);
  EXPECT_EQ(s.config.robot_id(), "lwr-cell-1");
  EXPECT_EQ(s.config.telemetry().fleet(), "lab");
  EXPECT_EQ(s.config.telemetry().state_rate(), 50);
  EXPECT_EQ(s.trial.max_continuations, 2);
  EXPECT_EQ(s.config.plan().tshix().samples(), 300u);
}

TEST(AgentConfig, TelemetryDefaultsAndBadFieldsAreNamed) {
  v1::AgentConfig c = example();
  c.mutable_telemetry()->clear_state_rate();
  learn::Skill skill;
  EXPECT_EQ(settle(c, &skill).config.telemetry().state_rate(), 50);
  c.mutable_telemetry()->set_fleet("lab*");  // a partition wildcard would reach other fleets
  EXPECT_EQ(error_of(c), "telemetry.fleet");
  c = example();
  c.mutable_telemetry()->set_state_rate(500);
  EXPECT_EQ(error_of(c), "telemetry.state_rate");
  c = example();
  c.mutable_telemetry()->set_domain(300);
  EXPECT_EQ(error_of(c), "telemetry.domain");
}

// README, "The real-time path": pinned and waking 150 us early kept the link best.
TEST(AgentConfig, RealtimePriorityAloneTakesTheMeasuredBestFriThreadAndSaysSo) {
  v1::AgentConfig c = example();
  c.set_realtime_priority(false);
  learn::Skill skill;
  AgentSettings plain = settle(c, &skill);
  EXPECT_FALSE(plain.config.has_fri_cpu());
  EXPECT_EQ(plain.config.fri_wake_early_us(), 0u);
  EXPECT_TRUE(plain.fri_thread_choice.empty());

  c.set_realtime_priority(true);
  const AgentSettings chosen = settle(c, &skill);
  EXPECT_EQ(chosen.config.fri_wake_early_us(), 150u);
  if (sysconf(_SC_NPROCESSORS_ONLN) >= 2) {
    EXPECT_EQ(chosen.config.fri_cpu(), sysconf(_SC_NPROCESSORS_ONLN) - 1);
    EXPECT_NE(chosen.fri_thread_choice.find("pinned to core"), std::string::npos);
  }
  EXPECT_NE(chosen.fri_thread_choice.find("measured best"), std::string::npos);

  c.set_fri_wake_early_us(0);  // said, not left unset: kept
  c.set_fri_cpu(0);
  const AgentSettings told = settle(c, &skill);
  EXPECT_EQ(told.config.fri_wake_early_us(), 0u);
  EXPECT_EQ(told.config.fri_cpu(), 0);
  EXPECT_TRUE(told.fri_thread_choice.empty());

  c.set_realtime_priority(false);  // a pin without priority would be ignored: refused
  EXPECT_EQ(error_of(c), "fri_cpu");
}

std::string refused_component(const v1::AgentConfig& c, v1::Skill message) {
  message.clear_id();  // edited here: the content hash is assigned again
  learn::Skill skill;
  try {
    settle(c, &skill, &message);
  } catch (const InputError& e) {
    return e.where();
  }
  return "";
}

TEST(AgentConfig, ASkillThatWouldPressHarderThanTheCellAllowsIsRefusedByComponent) {
  v1::AgentConfig c = example();
  v1::Skill message;
  convert::from_json(testing::read_file(c.skill()), c.skill(), &message);
  EXPECT_EQ(refused_component(c, message), "");
  c.set_skill_family("peg");  // a version from the registry is named by its family
  c.set_skill_registry("127.0.0.1:50052");
  v1::Skill pressing = message;
  pressing.mutable_press()->set_search(12);
  pressing.mutable_press()->set_seat(95);  // over the 80 N default
  EXPECT_EQ(refused_component(c, pressing), "skill_family peg (from the registry): press.seat");
  v1::Skill pushing = message;
  // The first component's fx, after its motion coordinates: a learned 200 N feed-forward.
  const int motion = message.motion_size();
  pushing.mutable_dynamics()->mutable_joint()->mutable_components(0)->set_mean(motion, 200);
  EXPECT_EQ(refused_component(c, pushing),
            "skill_family peg (from the registry): dynamics component 0 mean force");
}

TEST(AgentConfig, AnEnvelopeBoxThatHoldsNothingIsRefused) {
  v1::AgentConfig c = example();
  c.mutable_envelope()->set_z_min(0.2);
  c.mutable_envelope()->set_z_max(0.1);
  EXPECT_EQ(error_of(c), "envelope.z_max");
  c.mutable_envelope()->set_z_max(0.3);
  learn::Skill skill;
  const AgentSettings s = settle(c, &skill);
  EXPECT_EQ(s.trial.envelope.box_min.z(), 0.2);
  EXPECT_EQ(s.trial.envelope.box_max.z(), 0.3);
  EXPECT_TRUE(std::isinf(s.trial.envelope.box_max.x()));
  EXPECT_EQ(s.trial.envelope.max_tool_speed, 0.2);
}

// A taught fixture frame turns the plans' axes; the workspace box must contain its origin.
TEST(AgentConfig, ATaughtFrameTurnsThePlansAndMustBeInsideTheWorkspaceBox) {
  v1::AgentConfig c = example();
  c.mutable_task_frame()->set_origin("0.54,0,0.26");
  c.mutable_task_frame()->set_on_x("0.58,0.04,0.26");  // 45 degrees
  c.mutable_task_frame()->set_in_plane("0.5,0.04,0.26");
  learn::Skill skill;
  const AgentSettings s = settle(c, &skill);
  ASSERT_TRUE(s.controller.frame_yaw.has_value());
  EXPECT_NEAR(*s.controller.frame_yaw, std::atan(1.0), 1e-12);
  c.mutable_envelope()->set_x_max(0.5);
  EXPECT_EQ(error_of(c), "envelope.x_max");
  c.mutable_envelope()->set_x_max(0.6);
  c.mutable_envelope()->set_z_min(0.3);
  EXPECT_EQ(error_of(c), "envelope.z_min");
  c.mutable_envelope()->clear_z_min();
  c.mutable_task_frame()->set_on_x("0.55,0,0.26");  // 10 mm: too close
  EXPECT_EQ(error_of(c), "task_frame.on_x");
}

TEST(AgentConfig, PlannerReplicasAreCheckedAtStartByReplica) {
  v1::AgentConfig c = example();
  c.set_planner("10.0.0.2:50051, 10.0.0.3:50051");
  learn::Skill skill;
  EXPECT_NO_THROW(settle(c, &skill));
  c.set_planner("dns:///seek-planner:50051");
  EXPECT_NO_THROW(settle(c, &skill));
  c.set_planner("10.0.0.2:50051,10.0.0.3");
  EXPECT_EQ(error_of(c), "planner (replica 2)");
  c.set_planner("");
  c.set_reuse_last_plan(true);  // an in-process planner is never unavailable
  EXPECT_EQ(error_of(c), "reuse_last_plan");
}

TEST(AgentConfig, TheReflexDerivesItsTriggerFromTheChamferAndRefusesTheUnphysical) {
  learn::Skill skill;
  v1::AgentConfig c = example();
  AgentSettings s = settle(c, &skill);
  EXPECT_TRUE(s.trial.reflex.enabled);
  EXPECT_DOUBLE_EQ(s.trial.reflex.trigger_depth, 0.0002);  // 0.4 of h9-d9's 0.5 mm chamfer
  c.mutable_reflex()->set_chamfer(0.001);                  // the lead-in part
  EXPECT_DOUBLE_EQ(settle(c, &skill).trial.reflex.trigger_depth, 0.0004);
  c.mutable_reflex()->set_disabled(true);
  EXPECT_FALSE(settle(c, &skill).trial.reflex.enabled);
  // A trigger deeper than the engagement depth: the trial would count as seated first.
  c = example();
  c.mutable_reflex()->set_trigger_depth(0.02);
  EXPECT_EQ(error_of(c), "reflex.trigger_depth");
  c = example();
  c.mutable_trial()->set_force_limit(30);
  c.mutable_reflex()->set_press_force(40);  // above the force limit: the trial would abort
  EXPECT_EQ(error_of(c), "reflex.press_force");
  c = example();
  c.mutable_reflex()->set_lateral_stiffness(-5);
  EXPECT_EQ(error_of(c), "reflex.lateral_stiffness");
  c = example();
  c.mutable_reflex()->set_seat_time(60);
  EXPECT_EQ(error_of(c), "reflex.seat_time");
}

TEST(AgentConfig, PlanDefaultsAreWrittenOutSoRecordsSayWhatRan) {
  v1::AgentConfig c = example();
  c.mutable_plan()->mutable_tshix()->clear_samples();
  learn::Skill skill;
  EXPECT_EQ(settle(c, &skill).config.plan().tshix().samples(), 300u);
}

TEST(AgentConfig, ToldThePartsSweepWidthAndNoPlannerTheRobotSweepsWithCoverage) {
  v1::AgentConfig c = example();
  c.clear_plan();
  learn::Skill skill;
  EXPECT_EQ(settle(c, &skill).planner_name, "tshix");  // no width: the paper's planner
  c.mutable_plan()->set_sweep_width(0.0019);
  EXPECT_EQ(settle(c, &skill).planner_name, "coverage");
  c.mutable_plan()->mutable_tshix();  // a planner named is the planner run
  EXPECT_EQ(settle(c, &skill).planner_name, "tshix");
}

// In a secure fleet (telemetry.credentials) the robot runs only a skill a registry of the fleet
// signed, for the family it follows (robot_agent/agent/skill_admission.h).
TEST(AgentConfig, ASecureFleetsRobotRunsOnlySkillsTheFleetIssued) {
  const std::string dir =
      testing::scratch_directory("AgentConfig.SignedSkills." + std::to_string(getpid()));
  testing::seek_pki("init", dir + "/pki", {"--fleet", "lab"});
  testing::seek_pki("aggregator", dir + "/pki", {"registry"});
  testing::seek_pki("robot", dir + "/pki", {"lwr-cell-1"});
  v1::AgentConfig c = example();
  c.mutable_telemetry()->set_credentials(dir + "/pki/members/lwr-cell-1");
  v1::Skill message;
  convert::from_json(testing::read_file(c.skill()), c.skill(), &message);
  const auto refusal = [&](const v1::AgentConfig& config) -> std::string {
    learn::Skill skill;
    try {
      settle(config, &skill);
    } catch (const InputError& e) {
      return e.where() + " | " + e.detail();
    }
    return "";
  };
  const auto write = [&](const v1::Skill& skill, const std::string& name) {
    const std::string path = dir + "/" + name;
    std::ofstream(path) << convert::to_json(skill);
    return path;
  };

  EXPECT_EQ(refusal(c).rfind(c.skill() + ": signature | unsigned: ", 0), 0u) << refusal(c);
  v1::AgentConfig lab = c;
  lab.set_allow_unsigned_skills(true);
  EXPECT_EQ(refusal(lab), "");

  v1::Skill issued = message;
  telemetry::sign_skill(
      &issued, "peg", 2, 1.8e9,
      telemetry::IdentitySigner(telemetry::FleetCredentials(dir + "/pki/members/registry")));
  c.set_skill(write(issued, "issued.json"));
  learn::Skill skill;
  EXPECT_EQ(settle(c, &skill).skill_version, 2u);
  c.set_skill_family("socket");
  c.set_skill_registry("127.0.0.1:50052");
  EXPECT_EQ(refusal(c).rfind(c.skill() + ": signature.family | is 'peg'", 0), 0u) << refusal(c);
  c.set_skill_family("peg");
  EXPECT_EQ(refusal(c), "");

  v1::Skill tampered = issued;
  tampered.mutable_signature()->set_version(3);
  lab.set_skill(write(tampered, "tampered.json"));  // allowing unsigned skills allows no forgery
  EXPECT_EQ(refusal(lab).rfind(lab.skill() + ": signature | tampered: ", 0), 0u) << refusal(lab);
}

}  // namespace
}  // namespace seek::agent
