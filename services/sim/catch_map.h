#pragma once
// The cell's calibration record: how likely a pass over the hole catches the tool. The tool is
// pressed onto the surface and dragged along straight chords whose line passes the hole's axis
// (socket: the socket's centre) at a lateral offset b, in a direction d, with the tool turned
// by an angle a from the hole about z (the socket; the peg is round), at speed v, pressed with
// force F (a setpoint F / K_z below the surface), with stiffness K across the motion (1500 N/m
// along it, as the agent's search), with or without a feed-forward force along the motion that
// cancels the contact's friction (what a learned dynamics model predicts: the wrist sensor sees
// that friction, not the arm's). A pass catches when the tool seats to the engagement depth.
// Each cell repeats the pass with run-ups of different lengths (the arm's stick-slip then meets
// the hole at a different phase); P(caught | d, b, a, v, F, K) is the fraction that caught.
// The file format is services/records/catch_map_file.h.

#include <functional>
#include <string>
#include <vector>

#include "services/records/catch_map_file.h"
#include "services/sim/scene.h"

namespace seek::sim {

struct CatchMapOptions {
  std::vector<double> directions{0, 22.5, 45, 180, 202.5, 225};  // degrees from the x axis
  std::vector<double> offsets{0, 0.00025, 0.0005, 0.00075, 0.001, 0.00125, 0.0015, 0.002};  // m
  std::vector<double> angles{0};                         // degrees (the socket's defaults below)
  std::vector<double> speeds{0.002, 0.005, 0.01, 0.02};  // m/s
  std::vector<double> forces{10, 20};                    // N
  std::vector<double> stiffnesses{300, 1500};            // N/m across the motion
  std::vector<bool> feed_forward{false, true};
  double friction = 0.3;          // the scene's, for the feed-forward
  int passes = 4;                 // per cell
  double stiffness_along = 1500;  // N/m
  double stiffness_z = 100;       // N/m (the agent's)
  double stiffness_rz = 20;       // Nm/rad (the agent's)
  double chord = 0.02;            // m, centred on the hole
  double run_up = 0.00037;        // m added per repeated pass
  double dwell = 0.5;             // s held at the chord's end
  int threads = 2;
  std::string part;  // the part's name, for the file
};

// The socket's map: passes along and across the pins, and reversed; offsets out past its
// valleys; the plug turned up to table III's start angles; the agent's press and compliance.
// The chord is shorter, since the plug's body meets the recess walls 9.5 mm either side.
CatchMapOptions socket_catch_map_options();

// Every cell, in the order of the file (catch_map_file.h): feed-forward within stiffness within
// force within speed within angle within offset within direction. `progress` is called after
// each cell (done, total), one call at a time.
std::vector<records::CatchCell> measure_catch_map(
    const SceneParameters& scene, const CatchMapOptions& options,
    const std::function<void(int, int)>& progress = {});

// One pass; true if it seated. `direction` and `angle` in radians. Exposed for tests.
bool catch_pass(class SimulationCell& cell, const CatchMapOptions& options, double offset,
                double speed, double force, double stiffness, bool feed_forward, double direction,
                double run_up, double angle = 0);

}  // namespace seek::sim
