// seek-sim: a MuJoCo LWR4+ cell that plays the KUKA controller over FRI, for seek-agent or any
// FRI remote; and the scripted blind demonstrator. main() reads the options, settles them into
// a scene, and runs one of three jobs: the catch map, demonstrations, or the KRC.

#include <google/protobuf/util/json_util.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>

#include "seek/v1/campaign.pb.h"
#include "services/base/error.h"
#include "services/demonstration/demonstration_csv.h"
#include "services/fri/udp.h"
#include "services/sim/campaign.h"
#include "services/sim/catch_map.h"
#include "services/sim/demonstrator.h"
#include "services/sim/krc_loop.h"

namespace {

using Clock = std::chrono::steady_clock;
using seek::InputError;
std::atomic<bool> stop_requested{false};

void on_signal(int) { stop_requested = true; }

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string truth_line(const seek::sim::TrialTruth& t, const seek::sim::Scene& scene,
                       const std::string& kind, std::uint64_t seed) {
  seek::v1::TrialTruth m;
  m.set_trial(static_cast<std::uint32_t>(t.trial));
  m.set_campaign(t.campaign);
  m.set_started_within_catch(t.started_within_catch);
  m.set_engagement_depth(scene.engagement_depth);
  m.set_scene(kind);
  m.set_part(scene.part);
  m.set_catch_radius(scene.catch_radius);
  m.set_campaign_seed(seed);
  for (int i = 0; i < 3; ++i) m.add_hole(scene.hole[i]);
  for (int i = 0; i < 3; ++i) m.add_start_offset(t.start_offset[i]);
  m.set_inserted(t.inserted);
  m.set_time_to_insertion(t.time_to_insertion);
  m.set_duration(t.duration);
  m.set_max_force(t.max_force);
  m.set_max_raw_force(t.max_raw_force);
  m.set_min_distance(t.min_distance);
  m.set_max_depth(t.max_depth);
  m.set_reason(t.reason);
  m.set_agent_outcome(seek::fri::to_string(t.agent_outcome));
  if (t.controller_fault != seek::fri::ControllerFault::kNone) {
    m.set_controller_fault(std::string(seek::fri::to_string(t.controller_fault)));
  }
  seek::v1::TrialLink* link = m.mutable_link();
  link->set_answers_missed(t.link.answers_missed);
  link->set_answers_bridged(t.link.answers_bridged);
  link->set_faults_injected(t.link.faults_injected);
  link->set_worst_quality(seek::fri::to_string(t.link.worst_quality));
  link->set_max_measured_step(t.link.max_measured_step);
  link->set_max_commanded_step(t.link.max_commanded_step);
  link->set_injected(t.link.injected);
  for (const seek::sim::Dip& d : t.dips) {
    seek::v1::Dip* dip = m.add_dips();
    dip->set_start(d.start);
    dip->set_end(d.end);
    dip->set_depth(d.depth);
    dip->set_distance(d.distance);
    dip->set_inserted(d.inserted);
  }
  std::string line;
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  options.always_print_primitive_fields = true;
  (void)google::protobuf::util::MessageToJsonString(m, &line, options);
  return line;
}

// Everything the command line sets, and what settle() derives from it.
struct SimOptions {
  seek::sim::SceneParameters scene;
  seek::sim::CampaignOptions campaign;
  seek::sim::KrcLinkModel link;
  seek::sim::CatchMapOptions catch_map;
  std::string scene_name = "peg", remote = "127.0.0.1:49938", mode = "lockstep", output;
  double period = 0.001, answer_timeout = 0.02, duration = 0, engagement_depth = 0;
  int demonstrations = 0;
  bool quiet = false, realtime_priority = false;
  std::vector<double> hole_xy, start_centre, teacher_starts;
  std::vector<double> catch_directions, catch_forces, catch_stiffnesses;
  std::vector<double> sensor_bias, sensor_drift;
  seek::sim::WristSensorModel sensor;
  std::vector<std::string> fault_texts;
  std::vector<seek::sim::FaultSpec> faults;
  std::string stop_below = "bad", catch_map_output;
  std::int64_t campaign_id = -1;
};

void add_link_options(CLI::App& app, SimOptions& o) {
  app.add_option("--scene", o.scene_name,
                 "peg (2-D peg-in-hole) or socket (3-D Europlug-in-socket)")
      ->check(CLI::IsMember({"peg", "socket"}))
      ->capture_default_str();
  app.add_option("--remote", o.remote, "HOST:PORT where the FRI remote listens")
      ->capture_default_str();
  app.add_option("--period", o.period,
                 "FRI sample period, s (default: 0.001 in lockstep; 0.002 in realtime mode, the "
                 "shortest at which this stock-kernel VM kept its link for 10 minutes, README)")
      ->check(CLI::Range(0.001, 0.1));
  app.add_option(
         "--mode", o.mode,
         "lockstep: step when the answer arrives (as fast as the remote); realtime: keep the "
         "wall-clock period")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  app.add_option("--answer-timeout", o.answer_timeout,
                 "lockstep: s of wall time to wait for an answer before counting a miss (none is "
                 "awaited for a measurement a --fault lost or damaged)")
      ->check(CLI::Range(0.0001, 10.0))
      ->capture_default_str();
  app.add_option("--duration", o.duration,
                 "Stop after this many simulated seconds (0: when the campaign ends)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("-o,--output", o.output, "Folder for truth.jsonl, scene.xml and demonstrations");
  app.add_flag("--realtime-priority", o.realtime_priority,
               "SCHED_FIFO and locked memory (needs privileges)");

  const std::string link_group = "KRC link model (services/sim/README.md)";
  app.add_option("--fault", o.fault_texts,
                 "Inject a fault into the link (repeatable): loss:p=P, burst:length=N,every=S, "
                 "delay:mean=S[,jitter=S], duplicate:p=P, reorder:p=P, corrupt:p=P, "
                 "silence:at=S,for=S, wrong-id:p=P, wrong-size:p=P (services/sim/"
                 "fault_injection.h has what each is expected to do)")
      ->group(link_group);
  app.add_option("--stop-below", o.stop_below,
                 "Leave command mode when the graded quality falls below this: ok, bad (the "
                 "default: stop at unacceptable) or perfect")
      ->check(CLI::IsMember({"perfect", "ok", "bad"}))
      ->capture_default_str()
      ->group(link_group);
  app.add_option("--bridge-time", o.link.bridge_time,
                 "s of consecutive missing answers bridged by extrapolation before a safe stop")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group(link_group);
  app.add_option("--ok-answer-rate", o.link.grading.ok_answer_rate,
                 "Share of the last 100 answers in time for OK")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group(link_group);
  app.add_option("--bad-answer-rate", o.link.grading.bad_answer_rate,
                 "Share of the last 100 answers in time for BAD (below: unacceptable)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group(link_group);
  app.add_option("--ok-latency", o.link.grading.ok_latency,
                 "Mean answer latency for OK, in periods")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group(link_group);
  app.add_flag("-q,--quiet", o.quiet, "No progress lines");

  const std::string sensor_group = "Wrist sensor (ideal unless set; services/sim/README.md)";
  app.add_option("--tool-load", o.sensor.tool_mass,
                 "kg of tool below the sensor (KUKA's tool load): its weight is read until tared")
      ->check(CLI::Range(0.0, 10.0))
      ->group(sensor_group);
  app.add_option("--sensor-bias", o.sensor_bias,
                 "The reading's offset of the zero, fx,fy,fz N in the sensor's frame")
      ->delimiter(',')
      ->expected(3)
      ->group(sensor_group);
  app.add_option("--sensor-drift", o.sensor_drift,
                 "The zero's drift since the campaign began, fx,fy,fz N/s in the sensor's frame")
      ->delimiter(',')
      ->expected(3)
      ->group(sensor_group);
  app.add_option("--sensor-noise", o.sensor.noise,
                 "Std of each force component per sample, N (an ATI Mini45 SI-145-5: 0.07)")
      ->check(CLI::Range(0.0, 10.0))
      ->group(sensor_group);
}

void add_scene_options(CLI::App& app, SimOptions& o) {
  const std::string scene_group = "Scene";
  app.add_option("--hole", o.hole_xy, "Target position x,y in the world, m")
      ->delimiter(',')
      ->expected(2)
      ->group(scene_group);
  app.add_option("--hole-angle", o.scene.hole_angle, "Socket orientation about z, rad")
      ->group(scene_group);
  app.add_option("--friction", o.scene.friction,
                 "Coulomb friction tool-fixture (default: the part's)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(scene_group);
  seek::sim::ToolParameters& tool = o.scene.tool;
  app.add_option("--tool-mass", tool.mass, "Apparent Cartesian mass at the tool, kg")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(scene_group);
  app.add_option("--static-friction", tool.static_friction,
                 "The arm's static friction of the translation at the tool, N (while sliding the "
                 "friction opposes the velocity as a whole; at rest each axis holds this much)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(scene_group);
  app.add_option("--sliding-friction", tool.sliding_friction,
                 "The arm's sliding friction, N (at most the static)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(scene_group);
  app.add_option("--stribeck-velocity", tool.stribeck_velocity,
                 "Speed over which static friction falls to sliding, m/s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(scene_group);
}

void add_part_options(CLI::App& app, SimOptions& o) {
  const auto millimetres = [](double m) {
    return std::to_string(static_cast<int>(std::lround(m * 1000))) + " mm";
  };
  const std::string scene_group = "Scene";
  std::string part_list;
  for (const seek::sim::PegPart& p : seek::sim::peg_parts())
    part_list += std::string("\n  ") + p.name + ": " + p.description;
  app.add_option("--part", o.scene.part,
                 "peg: the part, a declared geometry and friction (services/sim/README.md \"The "
                 "parts\"); the flags below override its values:" +
                     part_list)
      ->capture_default_str()
      ->group(scene_group);
  seek::sim::PegParameters& peg = o.scene.peg;
  app.add_option("--peg-radius", peg.peg_radius, "peg: m")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(scene_group);
  app.add_option("--hole-radius", peg.hole_radius, "peg: m (above the peg radius)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(scene_group);
  app.add_option("--peg-chamfer", peg.peg_chamfer, "peg: m, 45-degree chamfer of its tip edge")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(scene_group);
  app.add_option("--hole-chamfer", peg.hole_chamfer, "peg: m, 45-degree chamfer of the hole")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(scene_group);
  app.add_option("--engagement-depth", o.engagement_depth,
                 "m below the surface that counts as seated (default: the scene's, " +
                     millimetres(o.scene.peg.engagement_depth) + " for the peg, " +
                     millimetres(o.scene.socket.engagement_depth) + " for the socket)")
      ->check(CLI::PositiveNumber)
      ->group(scene_group);
  app.add_option("--valley-width", o.scene.socket.valley_width, "socket: m")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(scene_group);
  app.add_option("--valley-depth", o.scene.socket.valley_depth, "socket: m")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(scene_group);
  app.add_option("--timestep", o.scene.solver.timestep,
                 "Physics timestep, s (the contact time constant follows at two steps)")
      ->check(CLI::Range(0.0001, 0.001))
      ->capture_default_str()
      ->group(scene_group);
}

void add_campaign_options(CLI::App& app, SimOptions& o) {
  const std::string campaign_group = "Campaign";
  app.add_option("--trials", o.campaign.trials, "Trials (0: until the remote sends stop)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(campaign_group);
  app.add_option("--seed", o.campaign.seed, "Seed of the start offsets")
      ->capture_default_str()
      ->group(campaign_group);
  app.add_option("--campaign-id", o.campaign_id,
                 "The campaign's id on the KRL and in the truth (default: the start time, s); "
                 "give one to compare two runs' truth files byte for byte")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{2147483647}))
      ->group(campaign_group);
  app.add_option("--start-centre", o.start_centre,
                 "Centre of the start region relative to the target, x,y m")
      ->delimiter(',')
      ->expected(2)
      ->group(campaign_group);
  app.add_option("--start-radius", o.campaign.start_radius, "Radius of the start region, m")
      ->capture_default_str()
      ->group(campaign_group);
  app.add_option("--start-std", o.campaign.start_std,
                 "Starts Gaussian around --start-centre with this standard deviation per axis, m, "
                 "instead of uniform in --start-radius (a fixture with a consistent error)")
      ->check(CLI::NonNegativeNumber)
      ->group(campaign_group);
  app.add_flag("--northern", o.campaign.northern_half,
               "Only the half of the start region with y >= its centre")
      ->group(campaign_group);
  app.add_option("--start-rz", o.campaign.start_rz, "Start angle uniform in +-this, rad")
      ->capture_default_str()
      ->group(campaign_group);
  app.add_option("--trial-time-limit", o.campaign.trial_time_limit,
                 "Simulated s before the program ends a trial")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(campaign_group);
}

void add_calibration_options(CLI::App& app, SimOptions& o) {
  const std::string calibration_group = "Calibration";
  app.add_option("--catch-map", o.catch_map_output,
                 "Measure P(caught | direction, offset, angle, speed, force, stiffness) of passes "
                 "over the hole (--scene peg with its --part, or socket) into this CSV, then exit "
                 "(services/records/catch_map_file.h; seekctl plot catch-map draws it)")
      ->group(calibration_group);
  app.add_option("--catch-passes", o.catch_map.passes,
                 "Passes per catch-map cell, each with a longer run-up (default: 4 peg, 3 socket)")
      ->check(CLI::Range(1, 64))
      ->group(calibration_group);
  app.add_option("--catch-directions", o.catch_directions,
                 "Directions of the passes, degrees from x (default: peg 0,22.5,45,180,202.5,225; "
                 "socket 0,90,180,270)")
      ->delimiter(',')
      ->check(CLI::Range(-360.0, 360.0))
      ->group(calibration_group);
  app.add_option("--catch-forces", o.catch_forces,
                 "Pressing forces, N (default: peg 10,20; socket 10)")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 150.0))
      ->group(calibration_group);
  app.add_option("--catch-stiffnesses", o.catch_stiffnesses,
                 "Stiffnesses across the motion, N/m (default: peg 300,1500; socket 300)")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 5000.0))
      ->group(calibration_group);
  app.add_option("--threads", o.catch_map.threads, "Threads measuring the catch map")
      ->check(CLI::Range(1, 64))
      ->capture_default_str()
      ->group(calibration_group);
}

void add_teacher_options(CLI::App& app, SimOptions& o) {
  const std::string teacher_group = "Demonstrator";
  app.add_option("--demonstrate", o.demonstrations,
                 "Record this many blind demonstrations into --output and exit")
      ->group(teacher_group);
  app.add_flag("--teach", o.campaign.teach,
               "Teaching campaign over FRI: the scripted teacher guides the robot each trial while "
               "the remote "
               "(seek-agent --record) commands zero stiffness and records")
      ->group(teacher_group);
  app.add_option("--teacher-speed", o.campaign.teacher.speed, "m/s")
      ->capture_default_str()
      ->group(teacher_group);
  app.add_option("--teacher-press", o.campaign.teacher.press_force, "N")
      ->capture_default_str()
      ->group(teacher_group);
  app.add_option("--teacher-tremor", o.campaign.teacher.tremor, "m")
      ->capture_default_str()
      ->group(teacher_group);
  app.add_option("--teacher-starts", o.teacher_starts,
                 "With --teach: x1,y1[,x2,y2...] where the teachers start, relative to the target, "
                 "m (one per trial, "
                 "cycling; the angle as --start-rz); default: worst-case starts around the target")
      ->delimiter(',')
      ->group(teacher_group);
}

// The peg part's values, then whichever of them a flag set (the part is then "-modified").
void settle_part(const CLI::App& app, SimOptions& o) {
  seek::sim::SceneParameters& s = o.scene;
  if (s.kind != seek::sim::SceneKind::kPeg) {
    if (app.count("--part"))
      throw InputError("--part",
                       "the socket scene has one part, the Europlug; --part is for "
                       "--scene peg");
    return;
  }
  const seek::sim::PegPart* part = nullptr;
  try {
    part = &seek::sim::peg_part(s.part);
  } catch (const std::invalid_argument& e) {
    throw InputError("", e.what());
  }
  const seek::sim::PegParameters given = s.peg;
  s.peg = part->geometry;
  bool modified = false;
  auto keep = [&](const char* flag, double from, double& to) {
    if (app.count(flag) == 0) return;
    to = from;
    modified = true;
  };
  keep("--peg-radius", given.peg_radius, s.peg.peg_radius);
  keep("--hole-radius", given.hole_radius, s.peg.hole_radius);
  keep("--peg-chamfer", given.peg_chamfer, s.peg.peg_chamfer);
  keep("--hole-chamfer", given.hole_chamfer, s.peg.hole_chamfer);
  if (app.count("--friction") == 0) {
    s.friction = part->friction;
  } else if (s.friction != part->friction) {
    modified = true;
  }
  if (modified) s.part += "-modified";
}

// What the flags imply: the realtime period, the parsed faults, the scene's part and hole, the
// start region. Throws InputError naming the flag.
void settle(const CLI::App& app, SimOptions& o) {
  if (o.mode == "realtime" && app.count("--period") == 0) o.period = 0.002;
  for (const std::string& text : o.fault_texts) o.faults.push_back(seek::sim::parse_fault(text));
  o.link.stop_below = o.stop_below == "perfect" ? seek::fri::Quality::kPerfect
                      : o.stop_below == "ok"    ? seek::fri::Quality::kOk
                                                : seek::fri::Quality::kBad;
  if (o.teacher_starts.size() % 2 != 0) {
    throw InputError("--teacher-starts",
                     std::to_string(o.teacher_starts.size()) + " numbers; expected pairs x,y");
  }
  for (std::size_t i = 0; i + 1 < o.teacher_starts.size(); i += 2)
    o.campaign.teacher_starts.emplace_back(o.teacher_starts[i], o.teacher_starts[i + 1]);
  o.scene.kind = seek::sim::parse_scene_kind(o.scene_name);
  settle_part(app, o);
  o.scene.solver.time_constant = 2 * o.scene.solver.timestep;
  if (o.engagement_depth > 0) {
    o.scene.peg.engagement_depth = o.engagement_depth;
    o.scene.socket.engagement_depth = o.engagement_depth;
  }
  if (o.hole_xy.size() == 2) o.scene.hole_position = {o.hole_xy[0], o.hole_xy[1]};
  if (o.start_centre.size() == 2) {
    o.campaign.start_centre = {o.start_centre[0], o.start_centre[1]};
  } else if (o.scene.kind == seek::sim::SceneKind::kSocket) {
    o.campaign.start_centre = {0, 0};  // the socket's middle; --northern for the paper's half
    o.campaign.start_radius = std::min(o.campaign.start_radius, 0.008);
  }
}

// --catch-map: P(caught) of passes over the hole into a CSV.
int measure_catch_map(const CLI::App& app, SimOptions& o, const seek::sim::Scene& scene) {
  const bool socket_scene = o.scene.kind == seek::sim::SceneKind::kSocket;
  seek::sim::CatchMapOptions options =
      socket_scene ? seek::sim::socket_catch_map_options() : seek::sim::CatchMapOptions{};
  options.passes = app.count("--catch-passes") ? o.catch_map.passes : options.passes;
  options.threads = o.catch_map.threads;
  options.friction = o.scene.friction;
  options.part = scene.part;
  if (!o.catch_directions.empty()) options.directions = o.catch_directions;
  if (!o.catch_forces.empty()) options.forces = o.catch_forces;
  if (!o.catch_stiffnesses.empty()) options.stiffnesses = o.catch_stiffnesses;
  const auto started = Clock::now();
  const std::vector<seek::records::CatchCell> cells =
      seek::sim::measure_catch_map(o.scene, options, [&](int done, int total) {
        if (!o.quiet && (done % 48 == 0 || done == total)) {
          std::printf("  catch map: %d/%d cells (%.0f s)\n", done, total, seconds_since(started));
          std::fflush(stdout);
        }
      });
  std::ofstream out(o.catch_map_output);
  out << seek::records::format_catch_map(cells);
  if (!out) {
    std::fprintf(stderr, "seek-sim: error: could not write %s\n", o.catch_map_output.c_str());
    return 1;
  }
  std::printf("seek-sim: catch map (%s %s) of %zu cells x %d passes in %.0f s -> %s\n",
              o.scene_name.c_str(), scene.part.c_str(), cells.size(), options.passes,
              seconds_since(started), o.catch_map_output.c_str());
  return 0;
}

// --demonstrate: the scripted teacher's blind demonstrations as CSV files.
int record_demonstrations(const SimOptions& o, const seek::sim::Scene& scene,
                          seek::sim::SimulationCell& cell) {
  if (o.output.empty()) throw InputError("--demonstrate", "needs --output DIR for the CSV files");
  const bool socket = o.scene.kind == seek::sim::SceneKind::kSocket;
  seek::Random random(o.campaign.seed);
  for (int i = 0; i < o.demonstrations; ++i) {
    // Worst-case starts, as in the paper: around the hole at the edge of the search area.
    const seek::sim::ToolVector start = seek::sim::teacher_start(scene, i, o.demonstrations, socket,
                                                                 random, o.campaign.start_height);
    const seek::sim::DemonstrationResult r =
        seek::sim::demonstrate(cell, start, socket, o.campaign.teacher,
                               o.campaign.seed * 1000 + static_cast<std::uint64_t>(i));
    char name[64];
    std::snprintf(name, sizeof name, "demo_%02d.csv", i + 1);
    std::ofstream(o.output + "/" + name) << format_demonstration_csv(r.demonstration);
    if (!o.quiet) {
      std::printf("demonstration %d/%d: %s after %.1f s (%ld samples) -> %s/%s\n", i + 1,
                  o.demonstrations, r.inserted ? "inserted" : "gave up", r.time,
                  static_cast<long>(r.demonstration.samples()), o.output.c_str(), name);
      std::fflush(stdout);
    }
  }
  if (cell.warnings() > 0)
    std::fprintf(stderr, "seek-sim: warning: MuJoCo raised %d warnings\n", cell.warnings());
  return 0;
}

// The controller's socket, at real-time priority if asked, with the signals that stop the loop.
std::unique_ptr<seek::fri::FriControllerSocket> open_controller(const SimOptions& o) {
  std::unique_ptr<seek::fri::FriControllerSocket> socket;
  try {
    const auto [host, port] = seek::fri::split_address(o.remote);
    socket = std::make_unique<seek::fri::FriControllerSocket>(host, port);
  } catch (const std::exception& e) {
    throw InputError("--remote " + o.remote, e.what());
  }
  if (o.realtime_priority) {
    sched_param priority{};
    priority.sched_priority = 80;
    if (sched_setscheduler(0, SCHED_FIFO, &priority) != 0 ||
        mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      std::fprintf(stderr,
                   "seek-sim: warning: no real-time priority (run as root or with CAP_SYS_NICE)\n");
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  prctl(PR_SET_TIMERSLACK, 1UL);  // wake when asked, not up to 50 us later
  return socket;
}

void print_trial(const seek::sim::TrialTruth& t, int trials, int inserted, int done,
                 double real_time_factor) {
  std::printf(
      "trial %d%s: %s%s%s, agent: %s, %.1f s simulated, peak force %.1f N (%d/%d "
      "inserted; %.1fx real time)\n",
      t.trial, trials > 0 ? ("/" + std::to_string(trials)).c_str() : "", t.reason.c_str(),
      t.started_within_catch ? " (started within the catch radius)" : "",
      t.inserted ? (" after " + std::to_string(t.time_to_insertion).substr(0, 5) + " s").c_str()
                 : "",
      seek::fri::to_string(t.agent_outcome), t.duration, t.max_force, inserted, done,
      real_time_factor);
  if (t.controller_fault != seek::fri::ControllerFault::kNone)
    std::printf("  the controller stopped it: %s\n",
                std::string(seek::fri::to_string(t.controller_fault)).c_str());
  std::fflush(stdout);
}

void print_link_figures(const seek::sim::KrcLoop& loop, const seek::sim::KrcController& krc,
                        bool realtime) {
  const seek::sim::KrcLoopFigures f = loop.figures();
  std::printf(
      "link: %llu periods, %llu answered, %llu missed (%llu bridged)\n",
      static_cast<unsigned long long>(f.periods), static_cast<unsigned long long>(f.answered),
      static_cast<unsigned long long>(f.missed), static_cast<unsigned long long>(krc.bridged()));
  if (!realtime) return;
  std::printf(
      "period lateness: p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us; %llu overrun(s) "
      "of a period\n",
      f.lateness_p50 * 1e6, f.lateness_p99 * 1e6, f.lateness_p999 * 1e6, f.lateness_max * 1e6,
      static_cast<unsigned long long>(f.overruns));
}

// The KRC: stream FRI to the remote and run the campaign, a truth line per trial.
int run_controller(SimOptions& o, const seek::sim::Scene& scene, seek::sim::SimulationCell& cell) {
  const std::unique_ptr<seek::fri::FriControllerSocket> socket = open_controller(o);
  o.campaign.campaign_id =
      static_cast<std::int32_t>(o.campaign_id >= 0 ? o.campaign_id : std::time(nullptr));
  seek::sim::KrcController krc(cell, o.period, {}, o.link);
  if (o.sensor_bias.size() == 3) o.sensor.bias = Eigen::Vector3d(o.sensor_bias.data());
  if (o.sensor_drift.size() == 3) o.sensor.drift = Eigen::Vector3d(o.sensor_drift.data());
  // Its own stream of the campaign seed: the noise does not move the starts' draws.
  krc.set_wrist_sensor(seek::sim::WristSensor(o.sensor, o.campaign.seed ^ 0x5e115011ULL));
  seek::sim::RobotProgram program(scene, o.campaign);
  std::ofstream truth;
  if (!o.output.empty()) truth.open(o.output + "/truth.jsonl", std::ios::app);
  if (!o.quiet) {
    std::printf(
        "seek-sim: %s scene, part %s (catch zone %.2f mm, seated at %.0f mm), streaming FRI to "
        "%s every %.1f ms in %s mode; %s\n",
        o.scene_name.c_str(), scene.part.c_str(), scene.catch_radius * 1000,
        scene.engagement_depth * 1000, o.remote.c_str(), o.period * 1000, o.mode.c_str(),
        o.campaign.trials > 0 ? (std::to_string(o.campaign.trials) + " trials").c_str()
                              : "trials until stopped");
    std::fflush(stdout);
  }
  seek::sim::KrcLoopOptions loop_options;
  loop_options.realtime = o.mode == "realtime";
  loop_options.answer_timeout = o.answer_timeout;
  loop_options.duration = o.duration;
  seek::sim::KrcLoop loop(krc, program, *socket,
                          seek::sim::FaultInjector(std::move(o.faults), o.campaign.seed),
                          loop_options);
  int inserted = 0, trials_done = 0, warnings_reported = 0;
  auto record = [&](const seek::sim::TrialTruth& t) {
    if (truth.is_open()) truth << truth_line(t, scene, o.scene_name, o.campaign.seed) << std::endl;
  };
  auto last_progress = Clock::now();
  while (!stop_requested && loop.period()) {
    for (const seek::sim::TrialTruth& t : loop.take_completed()) {
      ++trials_done;
      inserted += t.inserted ? 1 : 0;
      record(t);
      if (!o.quiet)
        print_trial(t, o.campaign.trials, inserted, trials_done, cell.time() / loop.wall_seconds());
    }
    if (cell.warnings() > warnings_reported) {
      warnings_reported = cell.warnings();
      std::fprintf(stderr, "seek-sim: warning: MuJoCo raised a warning (%d so far)\n",
                   warnings_reported);
    }
    if (!o.quiet && seconds_since(last_progress) > 10) {
      last_progress = Clock::now();
      std::printf(
          "  %.0f s simulated (%.1fx real time), FRI %s, quality %s, program: %s trial %d\n",
          cell.time(), cell.time() / loop.wall_seconds(),
          krc.state() == seek::fri::State::kCommand ? "command" : "monitor",
          seek::fri::to_string(krc.quality()), seek::fri::to_string(program.state()),
          program.trial());
      std::fflush(stdout);
    }
  }
  program.end_campaign(krc);
  for (const seek::sim::TrialTruth& t : loop.take_completed()) record(t);
  if (!o.quiet) {
    const double wall = loop.wall_seconds();
    std::printf("seek-sim: %d/%d trials inserted; %.1f s simulated in %.1f s (%.1fx real time)\n",
                inserted, trials_done, cell.time(), wall, cell.time() / wall);
    print_link_figures(loop, krc, loop_options.realtime);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "seek-sim: a simulated KUKA LWR4+ cell that plays the KRC over FRI (MuJoCo), with trial\n"
      "campaigns and ground truth, and a scripted blind demonstrator.",
      "seek-sim"};
  SimOptions o;
  add_link_options(app, o);
  add_scene_options(app, o);
  add_part_options(app, o);
  add_campaign_options(app, o);
  add_calibration_options(app, o);
  add_teacher_options(app, o);
  CLI11_PARSE(app, argc, argv);
  try {
    settle(app, o);
    const seek::sim::Scene scene = seek::sim::build_scene(o.scene);
    seek::sim::SimulationCell cell(scene);
    if (!o.output.empty()) {
      std::filesystem::create_directories(o.output);
      std::ofstream(o.output + "/scene.xml") << scene.mjcf;
    }
    if (!o.catch_map_output.empty()) return measure_catch_map(app, o, scene);
    if (o.demonstrations > 0) return record_demonstrations(o, scene, cell);
    return run_controller(o, scene, cell);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seek-sim: error: %s\n", e.what());
    return 2;
  }
}
