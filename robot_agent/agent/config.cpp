#include "robot_agent/agent/config.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "robot_agent/agent/plan_client.h"
#include "robot_agent/agent/telemetry_publisher.h"
#include "services/base/error.h"
#include "services/fri/udp.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/plan_convert.h"
#include "services/planner/convert/skill_convert.h"
#include "services/planner/plan/planner.h"
#include "services/rpc/replicas.h"

namespace seek::agent {
namespace {

std::string read_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(what, "cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

double in_range(double value, double low, double high, const std::string& field,
                const std::string& unit) {
  if (!std::isfinite(value) || value < low || value > high) {
    throw InputError(field, "must be in " + std::to_string(low).substr(0, 6) + ".." +
                                std::to_string(high).substr(0, 8) + " " + unit + ", got " +
                                std::to_string(value));
  }
  return value;
}

// A zero field takes its default; anything set must be in range.
double or_default(double value, double fallback, double low, double high, const std::string& field,
                  const std::string& unit) {
  return value == 0 ? fallback : in_range(value, low, high, field, unit);
}

}  // namespace

v1::AgentConfig read_config(const std::string& path) {
  v1::AgentConfig config;
  convert::from_json(read_file(path, "--config"), path, &config);
  return config;
}

AgentSettings settle(v1::AgentConfig c, learn::Skill* skill, const v1::Skill* skill_message) {
  AgentSettings s;
  if (c.robot_id().empty()) c.set_robot_id("robot-1");
  for (char ch : c.robot_id()) {
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.') {
      throw InputError("robot_id",
                       "'" + c.robot_id() + "' may hold letters, digits, '-', '_' and '.' only");
    }
  }
  if (c.fri_listen().empty())
    c.set_fri_listen("127.0.0.1:" + std::to_string(fri::kDefaultRemotePort));
  try {
    fri::split_address(c.fri_listen());
  } catch (const std::exception& e) {
    throw InputError("fri_listen", e.what());
  }
  if (c.journal().empty()) c.set_journal("seek-agent.journal");
  const PlanClientOptions client_defaults;
  c.set_planner_timeout(
      or_default(c.planner_timeout(), client_defaults.timeout, 0.01, 3600, "planner_timeout", "s"));
  c.set_planner_patience(or_default(c.planner_patience(), client_defaults.patience, 0.0, 86400,
                                    "planner_patience", "s"));
  if (!c.planner().empty()) rpc::split_replicas(c.planner(), "planner");
  if (c.reuse_last_plan() && c.planner().empty())
    throw InputError("reuse_last_plan", "an in-process planner is never unavailable; set planner");
  const v1::ClientTlsConfig& tls = c.planner_tls();
  if (tls.cert().empty() != tls.key().empty()) {
    throw InputError(tls.cert().empty() ? "planner_tls.cert" : "planner_tls.key",
                     "a client certificate and its key go together (mTLS): set both, or neither");
  }
  if (!tls.cert().empty() && tls.ca().empty()) {
    throw InputError("planner_tls.ca",
                     "mTLS needs the CA that signed seek-planner's certificate as well");
  }
  if (!tls.ca().empty() && c.planner().empty()) {
    throw InputError("planner_tls",
                     "secures the link to seek-planner; set planner (HOST:PORT) as well");
  }
  if (c.flight_recorder_cycles() == 0) c.set_flight_recorder_cycles(5000);
  if (c.flight_recorder_cycles() > 600000)
    throw InputError("flight_recorder_cycles", "must be at most 600000");
  if (c.fri_wake_early_us() > 5000)
    throw InputError("fri_wake_early_us", "must be at most 5000 (us before the next measurement)");
  if (c.fri_busy_poll() && c.fri_wake_early_us() > 0)
    throw InputError("fri_wake_early_us", "a busy poll never sleeps: give one of the two");
  if (c.fri_spin_us() > 500)
    throw InputError("fri_spin_us", "must be at most 500 (us of a 1000 us period)");
  if (c.has_fri_cpu()) {
    const long cores = sysconf(_SC_NPROCESSORS_CONF);
    if (c.fri_cpu() < 0 || c.fri_cpu() >= cores)
      throw InputError("fri_cpu", "core " + std::to_string(c.fri_cpu()) +
                                      " does not exist: this "
                                      "machine has cores 0 to " +
                                      std::to_string(cores - 1));
  }

  for (char ch : c.label()) {
    if (static_cast<unsigned char>(ch) < 0x20) {
      throw InputError("label",
                       "may not hold control characters (it names the trials in every table)");
    }
  }
  v1::TelemetryConfig* telemetry = c.mutable_telemetry();
  for (char ch : telemetry->fleet()) {
    // DDS partitions match '*' and '?' as wildcards: a fleet name must not reach other fleets.
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.') {
      throw InputError("telemetry.fleet", "'" + telemetry->fleet() +
                                              "' may hold letters, digits, '-', '_' and '.' only");
    }
  }
  if (telemetry->domain() > 232)
    throw InputError("telemetry.domain", "must be a DDS domain id, 0..232");
  telemetry->set_state_rate(
      or_default(telemetry->state_rate(), 50, 10, 100, "telemetry.state_rate", "Hz"));
  telemetry->set_republish_period(
      or_default(telemetry->republish_period(), 5, 0.1, 3600, "telemetry.republish_period", "s"));
  if (!telemetry->has_ack_wait()) telemetry->set_ack_wait(TelemetrySettings{}.stop_grace_seconds);
  if (!(telemetry->ack_wait() >= 0 && telemetry->ack_wait() <= 600))
    throw InputError("telemetry.ack_wait", "must be 0 to 600 s");

  // Defaults are the settings structs' own; the ranges are what the command sanitiser accepts.
  const v1::ControllerConfig& k = c.controller();
  const control::ControllerSettings& kd = s.controller;
  const control::CommandLimits limits;
  const auto stiffness = [&](double value, double fallback, const std::string& field) {
    return or_default(value, fallback, limits.min_stiffness, limits.max_stiffness, field, "N/m");
  };
  s.controller.motion_aligned_stiffness =
      !k.has_motion_aligned_stiffness() || k.motion_aligned_stiffness();
  s.controller.stiffness_along =
      stiffness(k.stiffness_along(), kd.stiffness_along, "controller.stiffness_along");
  s.controller.stiffness_perpendicular =
      stiffness(k.stiffness_perpendicular(), kd.stiffness_perpendicular,
                "controller.stiffness_perpendicular");
  s.controller.stiffness_z = stiffness(k.stiffness_z(), kd.stiffness_z, "controller.stiffness_z");
  s.controller.stiffness_rz =
      or_default(k.stiffness_rz(), kd.stiffness_rz, limits.min_stiffness_rz,
                 limits.max_stiffness_rz, "controller.stiffness_rz", "Nm/rad");
  s.controller.stiffness_tilt =
      or_default(k.stiffness_tilt(), kd.stiffness_tilt, limits.min_stiffness_rz,
                 limits.max_stiffness_rz, "controller.stiffness_tilt", "Nm/rad");
  s.controller.damping = or_default(k.damping(), kd.damping, limits.min_damping, limits.max_damping,
                                    "controller.damping", "(normalised)");
  s.controller.pressing_force =
      or_default(k.pressing_force(), kd.pressing_force, 0.0, 60, "controller.pressing_force", "N");
  s.controller.feed_forward = !c.plan().without_feed_forward();

  const v1::TrialConfig& t = c.trial();
  const control::TrialSettings& td = s.trial;
  s.trial.success_depth =
      or_default(t.success_depth(), td.success_depth, 0.0001, 0.1, "trial.success_depth", "m");
  s.trial.success_hold =
      or_default(t.success_hold(), td.success_hold, 0.001, 5, "trial.success_hold", "s");
  s.trial.force_limit =
      or_default(t.force_limit(), td.force_limit, 1, 150, "trial.force_limit", "N");
  s.trial.deviation_limit = or_default(t.deviation_limit(), td.deviation_limit, 0.0005, 0.5,
                                       "trial.deviation_limit", "m");
  s.trial.trial_timeout =
      or_default(t.trial_timeout(), td.trial_timeout, 0.1, 86400, "trial.trial_timeout", "s");
  if (t.has_max_continuations())
    s.trial.max_continuations = static_cast<int>(t.max_continuations());
  if (s.trial.max_continuations > control::kMaxPlansPerTrial - 1) {
    throw InputError("trial.max_continuations",
                     "must be at most " + std::to_string(control::kMaxPlansPerTrial - 1));
  }
  s.trial.ramp_time = or_default(t.ramp_time(), td.ramp_time, 0.01, 10, "trial.ramp_time", "s");
  s.trial.touch_speed =
      or_default(t.touch_speed(), td.touch_speed, 0.0001, 0.05, "trial.touch_speed", "m/s");
  s.trial.touch_force =
      or_default(t.touch_force(), td.touch_force, 0.1, 30, "trial.touch_force", "N");
  s.trial.touch_travel =
      or_default(t.touch_travel(), td.touch_travel, 0.0005, 0.1, "trial.touch_travel", "m");
  const v1::ReflexConfig& r = c.reflex();
  control::ReflexSettings& reflex = s.trial.reflex;
  reflex.enabled = !r.disabled();
  const double chamfer = or_default(r.chamfer(), 0.0005, 0.00005, 0.005, "reflex.chamfer", "m");
  // Deeper than the engagement depth, the trial would already count as seated.
  reflex.trigger_depth = or_default(r.trigger_depth(), 0.4 * chamfer, 0.00005,
                                    s.trial.success_depth, "reflex.trigger_depth", "m");
  reflex.lateral_stiffness = or_default(r.lateral_stiffness(), reflex.lateral_stiffness, 1, 1500,
                                        "reflex.lateral_stiffness", "N/m");
  reflex.press_force =
      or_default(r.press_force(), 0, 0.1, s.trial.force_limit, "reflex.press_force", "N");
  reflex.seat_time = or_default(r.seat_time(), reflex.seat_time, 0.05, 10, "reflex.seat_time", "s");
  s.trial.recording = !c.record_demonstrations().empty();
  s.trial.recording_period =
      or_default(c.recording_period(), td.recording_period, 0.001, 1, "recording_period", "s");
  s.trial.trace = !c.trace_folder().empty();
  if (s.trial.trace && s.trial.recording) {
    throw InputError("trace_folder",
                     "traces trials that run plans; recording mode runs none (unset one of them)");
  }

  if (!c.skill_family().empty() && c.skill_registry().empty()) {
    throw InputError("skill_registry",
                     "is needed to follow skill family '" + c.skill_family() +
                         "': the HOST:PORT of the seek-aggregator that keeps its versions");
  }
  if (c.continuation().empty()) c.set_continuation("repeat");
  if (c.continuation() != "repeat" && c.continuation() != "bayes") {
    throw InputError("continuation", "is '" + c.continuation() + "'; expected repeat or bayes");
  }
  if (c.continuation() == "bayes" && c.catch_map().empty()) {
    throw InputError("catch_map",
                     "is needed for Bayesian continuations: a seek-sim --catch-map CSV (the "
                     "detection probability of a pass)");
  }

  s.planner_name = "demonstration";  // recording: the teacher is the planner
  if (!s.trial.recording) {
    v1::Skill message;
    if (skill_message) {
      message = *skill_message;
    } else if (c.skill().empty()) {
      throw InputError("skill", "is needed to plan (or set record_demonstrations to record)");
    } else {
      convert::from_json(read_file(c.skill(), "skill"), c.skill(), &message);
    }
    const std::string source = skill_message ? "registry " + c.skill_registry() : c.skill();
    try {
      *skill = convert::from_proto(message, "skill");
    } catch (const InputError& e) {
      throw InputError(source + ": " + e.where(), e.detail());
    }
    s.skill_id = skill->id;
    // The demonstrators' press, where the configuration leaves it: the press while searching,
    // and the reflex's when they pressed harder once they felt the hole (within the limits the
    // configuration would be held to).
    if (k.pressing_force() == 0 && skill->press.search > 0)
      s.controller.pressing_force = std::min(skill->press.search, 60.0);
    if (r.press_force() == 0 && skill->press.seat > 1.2 * s.controller.pressing_force)
      reflex.press_force = std::min(skill->press.seat, 0.8 * s.trial.force_limit);
    // Told the part's sweep width and no planner, the robot sweeps at that width: on table I's
    // starts coverage seated 30/30 [89 %, 100 %], TSHIX with continuations 22/30 [56 %, 86 %]
    // (docs/experiments/planners.md). Without a width it has nothing to space its sweeps by.
    if (c.plan().planner_case() == v1::PlanOptions::PLANNER_NOT_SET && c.plan().sweep_width() > 0)
      convert::select_planner(PlannerKind::kCoverage, c.mutable_plan());
    // The plan options are checked against the skill now, not at the first trial.
    try {
      const plan::PlanRequest request = convert::from_proto(c.plan(), "plan");
      plan::validate_plan_request(*skill, request);
      // Defaults written out, so every record says what ran (samples 300, not "unset").
      *c.mutable_plan() = convert::to_proto(request);
      s.planner_name = plan::planner_name(request.planner);
    } catch (const InputError& e) {
      convert::rethrow_with_path_prefix(e, "plan");
    }
  }
  s.config = std::move(c);
  return s;
}

}  // namespace seek::agent
