#include "robot_agent/agent/config.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "robot_agent/agent/options.h"
#include "robot_agent/agent/skill_admission.h"
#include "robot_agent/agent/task_frame.h"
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

// The names a robot, a fleet or a label may carry.
void check_name(const std::string& value, const std::string& key) {
  for (char ch : value) {
    // DDS partitions match '*' and '?' as wildcards: a fleet name must not reach other fleets.
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.')
      throw InputError(key, "'" + value + "' may hold letters, digits, '-', '_' and '.' only");
  }
}

// What one key says about another, beyond the table's own ranges.
void check_connections(const v1::AgentConfig& c) {
  check_name(c.robot_id(), "robot_id");
  check_name(c.telemetry().fleet(), "telemetry.fleet");
  for (char ch : c.label()) {
    if (static_cast<unsigned char>(ch) < 0x20) {
      throw InputError("label",
                       "may not hold control characters (it names the trials in every table)");
    }
  }
  try {
    fri::split_address(c.fri_listen());
  } catch (const std::exception& e) {
    throw InputError("fri_listen", e.what());
  }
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
  if (c.fri_busy_poll() && c.fri_wake_early_us() > 0)
    throw InputError("fri_wake_early_us", "a busy poll never sleeps: give one of the two");
  if (c.has_fri_cpu() && !c.realtime_priority())
    throw InputError("fri_cpu", "pins the FRI thread with realtime_priority; set that as well");
  if (!c.skill_family().empty() && c.skill_registry().empty()) {
    throw InputError("skill_registry",
                     "is needed to follow skill family '" + c.skill_family() +
                         "': the HOST:PORT of the seek-aggregator that keeps its versions");
  }
  if (c.continuation() == "bayes" && c.catch_map().empty()) {
    throw InputError("catch_map",
                     "is needed for Bayesian continuations: a seek-sim --catch-map CSV (the "
                     "detection probability of a pass)");
  }
}

// The FRI thread's defaults with realtime priority: pinned to a core of its own and a timed
// receive, the pair that kept the link best on a 2-core machine (README, "The real-time path":
// 0 of 3 trials faulted, wake-up max 1.0 ms, against 1 of 3 and 11.8 ms for priority alone).
// Returns what was chosen and why, for the log; empty when nothing was.
std::string choose_fri_thread(v1::AgentConfig& c) {
  if (!c.realtime_priority()) {
    if (!c.has_fri_wake_early_us()) c.set_fri_wake_early_us(0);
    return "";
  }
  std::string chosen;
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (!c.has_fri_cpu() && cores >= 2) {
    c.set_fri_cpu(static_cast<std::int32_t>(cores - 1));
    chosen = "pinned to core " + std::to_string(cores - 1) + " (--fri-cpu)";
  }
  if (!c.has_fri_wake_early_us()) {
    c.set_fri_wake_early_us(c.fri_busy_poll() ? 0 : 150);
    if (!c.fri_busy_poll())
      chosen += std::string(chosen.empty() ? "" : ", ") + "waking 150 us early (--fri-wake-early)";
  }
  if (chosen.empty()) return "";
  return "FRI thread " + chosen +
         ": with realtime priority, the measured best on a 2-core machine (README, \"The "
         "real-time path\"); the simulator or other load belongs on another core";
}

control::ControllerSettings controller_of(const v1::AgentConfig& c) {
  const v1::ControllerConfig& k = c.controller();
  control::ControllerSettings s;
  s.motion_aligned_stiffness = !k.has_motion_aligned_stiffness() || k.motion_aligned_stiffness();
  s.stiffness_along = k.stiffness_along();
  s.stiffness_perpendicular = k.stiffness_perpendicular();
  s.stiffness_z = k.stiffness_z();
  s.stiffness_rz = k.stiffness_rz();
  s.stiffness_tilt = k.stiffness_tilt();
  s.damping = k.damping();
  if (k.pressing_force() > 0) s.pressing_force = k.pressing_force();
  s.feed_forward = !c.plan().without_feed_forward();
  return s;
}

control::SafetyEnvelope envelope_of(const v1::SafetyEnvelope& e) {
  control::SafetyEnvelope s;
  s.max_tool_speed = e.max_tool_speed();
  s.frozen_sensor_samples = static_cast<int>(e.frozen_sensor_samples());
  const struct {
    bool has_min, has_max;
    double min, max;
    const char* axis;
  } bounds[] = {{e.has_x_min(), e.has_x_max(), e.x_min(), e.x_max(), "x"},
                {e.has_y_min(), e.has_y_max(), e.y_min(), e.y_max(), "y"},
                {e.has_z_min(), e.has_z_max(), e.z_min(), e.z_max(), "z"}};
  for (int i = 0; i < 3; ++i) {
    const auto& b = bounds[i];
    if (b.has_min) s.box_min[i] = b.min;
    if (b.has_max) s.box_max[i] = b.max;
    if (b.has_min && b.has_max && b.min >= b.max) {
      throw InputError(std::string("envelope.") + b.axis + "_max", "must be above envelope." +
                                                                       std::string(b.axis) +
                                                                       "_min: the workspace "
                                                                       "box would hold nothing");
    }
  }
  return s;
}

control::TrialSettings trial_of(const v1::AgentConfig& c) {
  const v1::TrialConfig& t = c.trial();
  control::TrialSettings s;
  s.success_depth = t.success_depth();
  s.success_hold = t.success_hold();
  s.force_limit = t.force_limit();
  s.deviation_limit = t.deviation_limit();
  s.trial_timeout = t.trial_timeout();
  s.max_continuations = static_cast<int>(t.max_continuations());
  s.ramp_time = t.ramp_time();
  s.touch_speed = t.touch_speed();
  s.touch_force = t.touch_force();
  s.touch_travel = t.touch_travel();
  s.recording = !c.record_demonstrations().empty();
  s.recording_period = c.recording_period();
  s.trace = !c.trace_folder().empty();
  if (s.trace && s.recording) {
    throw InputError("trace_folder",
                     "traces trials that run plans; recording mode runs none (unset one of them)");
  }
  const v1::ReflexConfig& r = c.reflex();
  s.reflex.enabled = !r.disabled();
  s.reflex.trigger_depth = r.trigger_depth() > 0 ? r.trigger_depth() : 0.4 * r.chamfer();
  // Deeper than the engagement depth, the trial would already count as seated.
  if (s.reflex.trigger_depth > s.success_depth) {
    throw InputError("reflex.trigger_depth",
                     "must be at most trial.success_depth (" + std::to_string(s.success_depth) +
                         " m), the depth at which the trial counts as seated");
  }
  s.reflex.lateral_stiffness = r.lateral_stiffness();
  if (r.press_force() > s.force_limit) {
    throw InputError("reflex.press_force",
                     "must be at most trial.force_limit (" + std::to_string(s.force_limit) + " N)");
  }
  s.reflex.press_force = r.press_force();
  s.reflex.seat_time = r.seat_time();
  s.envelope = envelope_of(c.envelope());
  s.tare.enabled = !c.tare().disabled();
  s.tare.window = c.tare().window();
  s.tare.max_noise = c.tare().max_noise();
  s.tare.patience = c.tare().patience();
  const v1::DryRunConfig& d = c.dry_run();
  s.dry_run = {d.enabled(), d.height(), d.max_speed(), d.contact_force()};
  if (s.dry_run.enabled) s.max_continuations = 0;  // the trial's first plan, once
  if (s.tare.enabled && s.tare.patience < s.tare.window) {
    throw InputError("tare.patience", "must be at least tare.window (" +
                                          std::to_string(s.tare.window) +
                                          " s): the first window would already be too late");
  }
  return s;
}

}  // namespace

v1::AgentConfig read_config(const std::string& path) {
  v1::AgentConfig config;
  convert::from_json(read_file(path, "--config"), path, &config);
  return config;
}

AgentSettings settle(v1::AgentConfig c, learn::Skill* skill, const v1::Skill* skill_message) {
  if (c.planner() == "in-process") c.clear_planner();
  fill_defaults_and_check(c);
  check_connections(c);
  AgentSettings s;
  s.fri_thread_choice = choose_fri_thread(c);
  s.controller = controller_of(c);
  s.trial = trial_of(c);
  if (const std::optional<TaskFrame> frame = task_frame_of(c.task_frame())) {
    s.controller.frame_yaw = frame->yaw();
    // The fixture must be inside the box the trials may use.
    const char* axes[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      const double at = frame->origin[i];
      const auto& e = s.trial.envelope;
      const bool below = at < e.box_min[i];
      const bool above = at > e.box_max[i];
      if (!below && !above) continue;
      throw InputError(std::string("envelope.") + axes[i] + (below ? "_min" : "_max"),
                       std::string("the workspace box must contain the fixture: the taught "
                                   "frame's origin is at ") +
                           axes[i] + " = " + std::to_string(at) + " m, " +
                           (below ? "below " : "above ") +
                           std::to_string(below ? e.box_min[i] : e.box_max[i]) + " m");
    }
  }
  if (!c.arm().disabled()) {
    s.arm = kinematics::PathLimits{c.arm().joint_margin() * std::numbers::pi / 180,
                                   c.arm().speed_share(), c.arm().singular_margin()};
  }
  const v1::ControllerConfig& k = c.controller();
  const v1::ReflexConfig& r = c.reflex();
  control::ReflexSettings& reflex = s.trial.reflex;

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
    const std::string source =
        skill_message ? "skill_family " + c.skill_family() + " (from the registry)" : c.skill();
    try {
      *skill = convert::from_proto(message, "skill");
    } catch (const InputError& e) {
      throw InputError(source + ": " + e.where(), e.detail());
    }
    s.skill_id = skill->id;
    s.skill_trust = skill_trust(c.telemetry().credentials(), c.allow_unsigned_skills());
    check_skill_signature(s.skill_trust, message, c.skill_family(), source);
    s.skill_version = message.signature().version();
    check_skill_forces(*skill, s.trial.force_limit, source);
    // The demonstrators' press, where the configuration leaves it: the press while searching,
    // and the reflex's when they pressed harder once they felt the hole (within the limits the
    // configuration would be held to).
    if (k.pressing_force() == 0 && skill->press.search > 0)
      s.controller.pressing_force =
          std::min(skill->press.search, agent_option("controller.pressing_force").high);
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
