#include "robot_agent/agent/options.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "robot_agent/agent/plan_client.h"
#include "robot_agent/agent/telemetry_publisher.h"
#include "robot_agent/control/search_controller.h"
#include "robot_agent/control/trial_runner.h"
#include "services/base/error.h"
#include "services/fri/udp.h"

namespace seek::agent {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

constexpr double kDerived = std::numeric_limits<double>::quiet_NaN();

std::vector<AgentOption> make_table() {
  const control::ControllerSettings controller;
  const control::CommandLimits limits;
  const control::TrialSettings trial;
  const control::ReflexSettings reflex;
  const control::SafetyEnvelope envelope;
  const control::TareSettings tare;
  const control::DryRunSettings dry_run;
  const kinematics::PathLimits arm;
  const PlanClientOptions client;
  const TelemetrySettings telemetry;
  const double last_core = static_cast<double>(sysconf(_SC_NPROCESSORS_ONLN) - 1);
  const std::string connection = "Robot and planner", plan = "Planning", search = "Controller",
                    trials = "Trial", seat = "Hole-found reflex", records = "Records",
                    fleet = "Fleet telemetry (Cyclone DDS)", learning = "Fleet learning",
                    fri = "FRI thread", safety = "Safety envelope", sensor = "Wrist sensor";
  const auto row = [](std::string key, std::string flag, std::string group, std::string help) {
    AgentOption o;
    o.key = std::move(key);
    o.flag = std::move(flag);
    o.group = std::move(group);
    o.help = std::move(help);
    return o;
  };
  const auto text = [&](std::string key, std::string flag, std::string group, std::string help,
                        std::string fallback = "", std::vector<std::string> choices = {}) {
    AgentOption o = row(std::move(key), std::move(flag), std::move(group), std::move(help));
    o.text_fallback = std::move(fallback);
    o.choices = std::move(choices);
    return o;
  };
  const auto number = [&](std::string key, std::string flag, std::string group, std::string help,
                          double fallback, double low, double high, std::string unit,
                          std::string derived = "") {
    AgentOption o = row(std::move(key), std::move(flag), std::move(group), std::move(help));
    o.fallback = fallback;
    o.low = low;
    o.high = high;
    o.unit = std::move(unit);
    o.derived = std::move(derived);
    return o;
  };
  const auto toggle = [&](std::string key, std::string flag, std::string group, std::string help,
                          bool sets = true) {
    AgentOption o = row(std::move(key), std::move(flag), std::move(group), std::move(help));
    o.sets = sets;
    return o;
  };
  return {
      text("robot_id", "--robot-id", connection, "Names this robot in every record", "robot-1"),
      text("label", "--label", connection,
           "Free text on every record (an experiment's name); seekctl stats --by label"),
      text("fri_listen", "--fri-listen", connection, "HOST:PORT of the FRI remote",
           "127.0.0.1:" + std::to_string(fri::kDefaultRemotePort)),
      text("planner", "--planner", connection,
           "seek-planner HOST:PORT, several replicas joined by commas (called in turn; a failed "
           "call goes to the next), or a gRPC target such as dns:///planner:50051 resolving to "
           "several (balanced round robin); in-process (the default): plan in this process"),
      number("planner_timeout", "--planner-timeout", connection, "Per PlanSearch call",
             client.timeout, 0.01, 3600, "s"),
      number("planner_patience", "--planner-patience", connection,
             "Of retries over every replica before a trial is given up", client.patience, 0.01,
             86400, "s"),
      toggle("reuse_last_plan", "--reuse-last-plan", connection,
             "When no planner replica answers within the patience, run the last first plan "
             "again instead of giving the trial up"),
      text("planner_tls.ca", "--planner-tls-ca", connection,
           "Talk TLS to seek-planner, trusting this CA certificate (PEM)"),
      text("planner_tls.cert", "--planner-tls-cert", connection,
           "Client certificate (PEM) for mTLS to seek-planner"),
      text("planner_tls.key", "--planner-tls-key", connection,
           "Client private key (PEM) for mTLS to seek-planner"),

      text("skill", "--skill", plan, "Skill JSON to plan with (required unless recording)"),
      number("seed", "--seed", plan, "Base of the per-trial seeds", 0, 0, 0, ""),
      toggle("plan.without_feed_forward", "--no-feed-forward", plan,
             "No superposed wrench (the paper's controller analysis)"),
      number("plan.sweep_width", "--sweep-width", plan,
             "Twice the catch radius at the plans' speed; coverage, TSHIX at_sweep_width and "
             "optimal-effort ergodic plans need it, every plan then forecasts P(found). With no "
             "planner named (--planner-type, the config's plan), the plans are coverage at this "
             "width",
             0, 0, 0, "m"),

      toggle("controller.motion_aligned_stiffness", "--constant-stiffness", search,
             "The same planar stiffness in every direction (default: stiff along the motion, "
             "soft across it, the paper's policy)",
             false),
      number("controller.stiffness_along", "--stiffness-along", search, "Along the motion",
             controller.stiffness_along, limits.min_stiffness, limits.max_stiffness, "N/m"),
      number("controller.stiffness_perpendicular", "--stiffness-perpendicular", search,
             "Across the motion", controller.stiffness_perpendicular, limits.min_stiffness,
             limits.max_stiffness, "N/m"),
      number("controller.stiffness_z", "--stiffness-z", search,
             "Along z (the press is a setpoint below the surface)", controller.stiffness_z,
             limits.min_stiffness, limits.max_stiffness, "N/m"),
      number("controller.stiffness_rz", "--stiffness-rz", search, "About z",
             controller.stiffness_rz, limits.min_stiffness_rz, limits.max_stiffness_rz, "Nm/rad"),
      number("controller.stiffness_tilt", "--stiffness-tilt", search,
             "About x and y: upright, yet able to tilt", controller.stiffness_tilt,
             limits.min_stiffness_rz, limits.max_stiffness_rz, "Nm/rad"),
      number("controller.damping", "--damping", search, "Normalised damping", controller.damping,
             limits.min_damping, limits.max_damping, ""),
      number("controller.pressing_force", "--pressing-force", search,
             "Onto the surface while searching, when the plan carries none", kDerived, 0, 60, "N",
             "the demonstrators' press from the skill, else " +
                 std::to_string(static_cast<int>(controller.pressing_force)) + " N"),

      number("trial.success_depth", "--success-depth", trials,
             "Below the contact height: seated (the engagement depth)", trial.success_depth, 0.0001,
             0.1, "m"),
      number("trial.success_hold", "--success-hold", trials, "Held that deep: seated",
             trial.success_hold, 0.001, 5, "s"),
      number("trial.force_limit", "--force-limit", trials,
             "Low-passed contact force that ends a trial", trial.force_limit, 1, 150, "N"),
      number("trial.deviation_limit", "--deviation-limit", trials,
             "Between setpoint and tool in the plane that ends a trial", trial.deviation_limit,
             0.0005, 0.5, "m"),
      number("trial.trial_timeout", "--trial-timeout", trials, "In command mode",
             trial.trial_timeout, 0.1, 86400, "s"),
      number("trial.max_continuations", "--max-continuations", trials,
             "Further plans from where one ran out without success (the paper: 0)",
             trial.max_continuations, 0, control::kMaxPlansPerTrial - 1, ""),
      number("trial.ramp_time", "--ramp-time", trials, "Of the ramp to a hold at a trial's end",
             trial.ramp_time, 0.01, 10, "s"),
      number("trial.touch_speed", "--touch-speed", trials,
             "The setpoint descends at to find the surface", trial.touch_speed, 0.0001, 0.05,
             "m/s"),
      number("trial.touch_force", "--touch-force", trials, "Pushing back: the surface",
             trial.touch_force, 0.1, 30, "N"),
      number("trial.touch_travel", "--touch-travel", trials,
             "Below the start without a surface: no contact", trial.touch_travel, 0.0005, 0.1, "m"),

      toggle("reflex.disabled", "--no-reflex", seat,
             "Run every plan to its end without the hole-found reflex (the paper's robot)"),
      number("reflex.chamfer", "--chamfer", seat,
             "The hole's edge chamfer (the part's; h9-d9 by default)", 0.0005, 0.00005, 0.005, "m"),
      number("reflex.trigger_depth", "--trigger-depth", seat,
             "Below the contact height that triggers, up to trial.success_depth", kDerived, 0.00005,
             0.1, "m", "0.4 of reflex.chamfer"),
      number("reflex.lateral_stiffness", "--reflex-stiffness", seat,
             "In the plane while seating: the chamfer centres the tool", reflex.lateral_stiffness,
             1, 1500, "N/m"),
      number("reflex.press_force", "--reflex-press", seat,
             "Onto the surface while seating, up to trial.force_limit", kDerived, 0.1, 150, "N",
             "the demonstrators' seating press where harder than the search's, else the "
             "search's"),
      number("reflex.seat_time", "--seat-time", seat, "To seat before the plan resumes",
             reflex.seat_time, 0.05, 10, "s"),

      toggle("tare.disabled", "--no-tare", sensor,
             "Do not tare the force/torque reading before each trial's touch (a sensor whose "
             "driver tares it)"),
      number("tare.window", "--tare-window", sensor,
             "Averaged with the robot still in free space: the sensor's offset", tare.window, 0.02,
             2, "s"),
      number("tare.max_noise", "--tare-max-noise", sensor,
             "Largest standard deviation of a force component over the window: steady enough to "
             "tare",
             tare.max_noise, 0.01, 10, "N"),
      number("tare.patience", "--tare-patience", sensor,
             "Of windows before a trial whose reading never holds steady ends (sensor fault)",
             tare.patience, 0.05, 60, "s"),

      toggle("dry_run.enabled", "--dry-run", safety,
             "Run each trial's first plan in the air above the touched surface, without "
             "pressing, slowly, with a person watching: the first motion of a new plan (outcome "
             "\"dry run\", which no statistic counts)"),
      number("dry_run.height", "--dry-run-height", safety, "Above the touched surface",
             dry_run.height, 0.001, 0.1, "m"),
      number("dry_run.max_speed", "--dry-run-max-speed", safety,
             "A plan faster is refused before it runs (T1 allows 0.25)", dry_run.max_speed, 0.001,
             0.25, "m/s"),
      text("dry_run.figures", "--plan-figures", safety,
           "Draw each plan over the fixture frame, with the arm's joints along it, as "
           "DIR/trial-N-plan-ID.svg before it runs (default seek-dry-run in a dry run; set "
           "without --dry-run, every plan is drawn)"),
      number("dry_run.contact_force", "--dry-run-contact-force", safety,
             "In the air: the plan met something, and the dry run ends at the force limit",
             dry_run.contact_force, 0.5, 20, "N"),

      text("task_frame.origin", "--frame-origin", safety,
           "The fixture frame's origin, taught: x,y,z in the base frame (m); with --frame-x-point "
           "and --frame-plane-point, plans run in the fixture's axes"),
      text("task_frame.on_x", "--frame-x-point", safety,
           "A point on the fixture frame's +x axis, taught: x,y,z (m), at least 20 mm from the "
           "origin"),
      text("task_frame.in_plane", "--frame-plane-point", safety,
           "A point in the fixture's plane on its +y side, taught: x,y,z (m), at least 20 mm "
           "off the x axis"),
      toggle("arm.disabled", "--no-arm-check", safety,
             "Do not walk plans through the LWR4+'s kinematics before they run (a robot that is "
             "not an LWR4+)"),
      number("arm.joint_margin", "--joint-margin", safety,
             "Kept from each joint's range (A2, A4, A6 +-120, the others +-170 deg): a plan "
             "whose walk comes closer is refused before it runs",
             arm.joint_margin * 180 / std::numbers::pi, 0, 30, "deg"),
      number("arm.speed_share", "--joint-speed-share", safety,
             "Of each axis's speed (110-204 deg/s) a plan's step may need, or it is refused",
             arm.speed_share, 0.05, 1, ""),
      number("arm.singular_margin", "--singular-margin", safety,
             "Least smallest singular value of the arm's Jacobian (rotation rows scaled by the "
             "0.39 m forearm) along a plan, or it is refused; the cell's home posture has 0.20",
             arm.singular_margin, 0, 0.3, "m/rad"),

      number("envelope.max_tool_speed", "--max-tool-speed", safety,
             "Of the measured tool, low-passed over 5 ms: faster ends the trial (a pose that "
             "jumps does too)",
             envelope.max_tool_speed, 0.001, 0.25, "m/s"),
      number("envelope.x_min", "--workspace-x-min", safety,
             "The workspace box in the base frame: the tool below this ends the trial", kDerived,
             -3, 3, "m", "unbounded"),
      number("envelope.x_max", "--workspace-x-max", safety,
             "The workspace box in the base frame: the tool above this ends the trial", kDerived,
             -3, 3, "m", "unbounded"),
      number("envelope.y_min", "--workspace-y-min", safety,
             "The workspace box in the base frame: the tool below this ends the trial", kDerived,
             -3, 3, "m", "unbounded"),
      number("envelope.y_max", "--workspace-y-max", safety,
             "The workspace box in the base frame: the tool above this ends the trial", kDerived,
             -3, 3, "m", "unbounded"),
      number("envelope.z_min", "--workspace-z-min", safety,
             "The workspace box in the base frame: the tool below this ends the trial", kDerived,
             -3, 3, "m", "unbounded"),
      number("envelope.z_max", "--workspace-z-max", safety,
             "The workspace box in the base frame: the tool above this ends the trial", kDerived,
             -3, 3, "m", "unbounded"),
      number("envelope.frozen_sensor_samples", "--frozen-sensor-samples", safety,
             "Of an unchanged force/torque reading in contact while the tool moves 0.5 mm: a "
             "frozen sensor ends the trial",
             envelope.frozen_sensor_samples, 10, 100000, ""),

      text("journal", "--journal", records, "Outcome journal file", "seek-agent.journal"),
      text("flight_recorder", "--flight-recorder", records,
           "Folder for flight records of aborted trials"),
      number("flight_recorder_cycles", "--flight-recorder-cycles", records,
             "FRI cycles a flight record keeps", 5000, 1, 600000, ""),
      text("trace_folder", "--trace", records,
           "Folder for a CSV trace of every trial (pose, setpoint, wrenches)"),
      number("recording_period", "--recording-period", records,
             "Between recorded (or traced) samples", trial.recording_period, 0.001, 1, "s"),
      text("plan_folder", "--keep-plans", records,
           "Folder to keep every plan run in, as <plan id>.json"),
      number("max_trials", "--max-trials", records,
             "Stop after this many trials (0: until the program stops)", 0, 0, 0, ""),
      text("record_demonstrations", "--record", records,
           "Recording mode: zero stiffness, write demonstrations into this folder"),

      // The fleet's name, domain, Cyclone configuration and credentials are the flags that
      // seek-agent and seek-aggregator share (services/telemetry/fleet_flags.h).
      text("telemetry.fleet", "", fleet, "The DDS partition; empty: publish nothing"),
      number("telemetry.domain", "", fleet, "DDS domain id", 0, 0, 232, ""),
      text("telemetry.dds_config", "", fleet, "Cyclone XML, a file or inline"),
      text("telemetry.credentials", "", fleet,
           "A robot's member folder from deploy/pki/seek-pki: a secure fleet"),
      number("telemetry.state_rate", "--state-rate", fleet, "RobotState samples per second", 50, 10,
             100, "Hz"),
      number("telemetry.republish_period", "--republish-period", fleet,
             "Between republications of unacknowledged outcomes", telemetry.republish_seconds, 0.1,
             3600, "s"),
      number("telemetry.ack_wait", "--ack-wait", fleet,
             "At a clean stop, for the aggregator to acknowledge what is pending; what is left "
             "is published again at the next start",
             telemetry.stop_grace_seconds, 0, 600, "s"),

      text("skill_family", "--skill-family", learning,
           "Follow this skill family: before each trial, its newest version from the registry "
           "(--skill, if given, is the version to start with)"),
      text("skill_registry", "--skill-registry", learning,
           "HOST:PORT of the seek-aggregator that keeps the family's versions"),
      toggle("allow_unsigned_skills", "--allow-unsigned-skills", learning,
             "In a secure fleet, also run skills no registry signed (a lab cell); a skill that "
             "carries a signature must still verify"),
      text("registry_tls.ca", "--registry-tls-ca", learning,
           "Talk TLS to the registry, trusting this CA certificate (PEM)"),
      text("registry_tls.cert", "--registry-tls-cert", learning,
           "Client certificate (PEM) for mTLS to the registry"),
      text("registry_tls.key", "--registry-tls-key", learning,
           "Client private key (PEM) for mTLS to the registry"),
      text("continuation", "--continuation", learning,
           "repeat: a continuation plans the skill's distribution again; bayes: the posterior "
           "after not finding the hole along the plans so far",
           "repeat", {"repeat", "bayes"}),
      text("catch_map", "--catch-map", learning,
           "seek-sim --catch-map CSV: the detection probability for bayes continuations"),

      toggle("realtime_priority", "--realtime-priority", fri,
             "SCHED_FIFO and locked memory for the FRI thread"),
      number("fri_cpu", "--fri-cpu", fri,
             "With --realtime-priority: pin the FRI thread to this core", kDerived, 0, last_core,
             "",
             "with --realtime-priority the last core where there are two or more, else unpinned"),
      number("fri_spin_us", "--fri-spin", fri,
             "To poll for the next measurement before sleeping: for a simulator in lockstep", 0, 0,
             500, "us"),
      toggle("fri_busy_poll", "--fri-busy-poll", fri,
             "Poll for each measurement without sleeping (a whole core for the FRI thread). With "
             "SCHED_FIFO the kernel throttles a thread that never sleeps (50 ms of every second "
             "by default): on a 2-core machine that ends trials; prefer --fri-wake-early"),
      number("fri_wake_early_us", "--fri-wake-early", fri,
             "Timed receive: sleep until this long before the next measurement is due, then poll "
             "for it (0: sleep until it comes)",
             kDerived, 0, 5000, "us", "150 with --realtime-priority, else 0"),
      text("fri_trace", "--fri-trace", fri,
           "Trace every FRI cycle into this CSV (arrival, wake-up, answer, core, context "
           "switches, page faults) and log where the time went; adds one getrusage per cycle"),
  };
}

std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string help_of(const AgentOption& o) {
  std::string help = o.help;
  const std::string unit = o.unit.empty() ? "" : " " + o.unit;
  std::vector<std::string> notes;
  if (!o.derived.empty()) notes.push_back("default: " + o.derived);
  if (!o.text_fallback.empty()) notes.push_back("default " + o.text_fallback);
  if (o.ranged()) {
    if (o.derived.empty()) notes.push_back("default " + number_text(o.fallback) + unit);
    notes.push_back(number_text(o.low) + " to " + number_text(o.high) + unit);
  }
  help += " (";
  for (size_t i = 0; i < notes.size(); ++i) help += (i ? "; " : "") + notes[i];
  help += notes.empty() ? "" : "; ";
  return help + "config " + o.key + ")";
}

struct Field {
  Message* message;
  const FieldDescriptor* field;
};

Field field_of(Message& root, const std::string& key) {
  Message* message = &root;
  for (std::size_t start = 0;;) {
    const std::size_t dot = key.find('.', start);
    const FieldDescriptor* field =
        message->GetDescriptor()->FindFieldByName(key.substr(start, dot - start));
    if (!field) throw std::logic_error("seek.v1.AgentConfig has no field " + key);
    if (dot == std::string::npos) return {message, field};
    message = message->GetReflection()->MutableMessage(message, field);
    start = dot + 1;
  }
}

// Set: present, where the field has presence (0 may then be meant); else not zero.
bool is_set(const Field& f) { return f.message->GetReflection()->HasField(*f.message, f.field); }

double number_of(const Field& f) {
  const auto* r = f.message->GetReflection();
  switch (f.field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return r->GetDouble(*f.message, f.field);
    case FieldDescriptor::CPPTYPE_UINT32:
      return r->GetUInt32(*f.message, f.field);
    case FieldDescriptor::CPPTYPE_INT32:
      return r->GetInt32(*f.message, f.field);
    case FieldDescriptor::CPPTYPE_UINT64:
      return static_cast<double>(r->GetUInt64(*f.message, f.field));
    default:
      throw std::logic_error(f.field->full_name() + " is not a number");
  }
}

void set_number(const Field& f, double value) {
  const auto* r = f.message->GetReflection();
  switch (f.field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return r->SetDouble(f.message, f.field, value);
    case FieldDescriptor::CPPTYPE_UINT32:
      return r->SetUInt32(f.message, f.field, static_cast<std::uint32_t>(value));
    case FieldDescriptor::CPPTYPE_INT32:
      return r->SetInt32(f.message, f.field, static_cast<std::int32_t>(value));
    case FieldDescriptor::CPPTYPE_UINT64:
      return r->SetUInt64(f.message, f.field, static_cast<std::uint64_t>(value));
    default:
      throw std::logic_error(f.field->full_name() + " is not a number");
  }
}

bool is_integer(const FieldDescriptor* field) {
  return field->cpp_type() != FieldDescriptor::CPPTYPE_DOUBLE;
}

// The flag's text as the field's type: CLI11 has checked it is a number of that kind.
void set_from_text(const Field& f, const std::string& text) {
  const auto* r = f.message->GetReflection();
  switch (f.field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_STRING:
      return r->SetString(f.message, f.field, text);
    case FieldDescriptor::CPPTYPE_UINT64:
      return r->SetUInt64(f.message, f.field, std::stoull(text));
    default:
      return set_number(f, std::stod(text));
  }
}

// A whole number for an integer field, in range when ranged.
CLI::Validator integer_check(const AgentOption& o) {
  return CLI::Validator(
      [&o](std::string& text) -> std::string {
        unsigned long long value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error != std::errc() || end != text.data() + text.size())
          return "must be a whole number, not '" + text + "'";
        if (o.ranged() &&
            (static_cast<double>(value) < o.low || static_cast<double>(value) > o.high))
          return "must be in " + number_text(o.low) + " to " + number_text(o.high);
        return "";
      },
      "");
}

}  // namespace

const std::vector<AgentOption>& agent_options() {
  static const std::vector<AgentOption> table = make_table();
  return table;
}

const AgentOption& agent_option(const std::string& key) {
  for (const AgentOption& o : agent_options()) {
    if (o.key == key) return o;
  }
  throw std::out_of_range("no seek-agent option has the key " + key);
}

void OptionFlags::add_to(CLI::App& app) {
  v1::AgentConfig probe;
  for (const AgentOption& o : agent_options()) {
    if (o.flag.empty()) continue;
    Bound& b = bound_.emplace_back();
    b.option = &o;
    const FieldDescriptor* field = field_of(probe, o.key).field;
    if (field->cpp_type() == FieldDescriptor::CPPTYPE_BOOL) {
      b.cli = app.add_flag(o.flag, b.on, help_of(o));
    } else {
      b.cli = app.add_option(o.flag, b.text, help_of(o));
      if (field->cpp_type() == FieldDescriptor::CPPTYPE_STRING) {
        if (!o.choices.empty()) b.cli->check(CLI::IsMember(o.choices));
      } else if (is_integer(field)) {
        b.cli->check(integer_check(o))->type_name("UINT");
      } else {
        CLI::Validator check =
            o.ranged() ? CLI::Validator(CLI::Range(o.low, o.high)) : CLI::Validator(CLI::Number);
        b.cli->check(check.description(""))->type_name("NUMBER");
      }
    }
    b.cli->group(o.group);
  }
}

void OptionFlags::apply(v1::AgentConfig& config) const {
  for (const Bound& b : bound_) {
    if (b.cli->count() == 0) continue;
    const Field f = field_of(config, b.option->key);
    if (f.field->cpp_type() == FieldDescriptor::CPPTYPE_BOOL) {
      f.message->GetReflection()->SetBool(f.message, f.field, b.option->sets);
    } else {
      set_from_text(f, b.text);
    }
  }
}

void fill_defaults_and_check(v1::AgentConfig& config) {
  for (const AgentOption& o : agent_options()) {
    const Field f = field_of(config, o.key);
    if (f.field->cpp_type() == FieldDescriptor::CPPTYPE_STRING) {
      const auto* r = f.message->GetReflection();
      const std::string value = r->GetString(*f.message, f.field);
      if (value.empty() && !o.text_fallback.empty()) {
        r->SetString(f.message, f.field, o.text_fallback);
      } else if (!value.empty() && !o.choices.empty() &&
                 std::find(o.choices.begin(), o.choices.end(), value) == o.choices.end()) {
        std::string expected;
        for (const std::string& c : o.choices) expected += (expected.empty() ? "" : " or ") + c;
        throw InputError(o.key, "is '" + value + "'; expected " + expected);
      }
      continue;
    }
    if (f.field->cpp_type() == FieldDescriptor::CPPTYPE_BOOL || !o.ranged()) continue;
    if (!is_set(f)) {
      if (!std::isnan(o.fallback)) set_number(f, o.fallback);
      continue;
    }
    const double value = number_of(f);
    if (!std::isfinite(value) || value < o.low || value > o.high) {
      const std::string unit = o.unit.empty() ? "" : " " + o.unit;
      throw InputError(o.key, "must be in " + number_text(o.low) + " to " + number_text(o.high) +
                                  unit + ", got " + number_text(value));
    }
  }
}

}  // namespace seek::agent
