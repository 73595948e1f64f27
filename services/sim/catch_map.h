#pragma once
// The cell's calibration record: how likely a pass over the hole catches the peg. The peg is
// pressed onto the surface and dragged along straight chords that pass the hole's axis at a
// lateral offset b, at speed v, pressed with force F (a setpoint F / K_z below the surface),
// with stiffness K across the motion (1500 N/m along it, as the agent's search), with or without
// a feed-forward force along the motion that cancels the contact's friction (what a learned
// dynamics model predicts: the wrist sensor sees that friction, not the arm's). A pass catches
// when the peg seats to the engagement depth. Each cell of the map repeats the pass along the
// four axis directions with run-ups of different lengths (the arm's stick-slip then meets the
// hole at a different phase); P(caught | b, v, F, K) is the fraction that caught.

#include <functional>
#include <string>
#include <vector>

#include "services/sim/scene.h"

namespace seek::sim {

struct CatchMapOptions {
  std::vector<double> offsets{0, 0.00025, 0.0005, 0.00075, 0.001, 0.0015, 0.002};  // m
  std::vector<double> speeds{0.002, 0.005, 0.01, 0.02};                            // m/s
  std::vector<double> forces{10, 20};                                              // N
  std::vector<double> stiffnesses{300, 1500};  // N/m across the motion
  std::vector<bool> feed_forward{false, true};
  double friction = 0.3;          // the scene's, for the feed-forward
  int passes = 8;                 // per cell
  double stiffness_along = 1500;  // N/m
  double stiffness_z = 100;       // N/m (the agent's)
  double chord = 0.02;            // m, centred on the hole
  double dwell = 0.5;             // s held at the chord's end
  int threads = 2;
};

struct CatchCell {
  double offset = 0, speed = 0, force = 0, stiffness = 0;
  bool feed_forward = false;
  int passes = 0, caught = 0;
  double probability() const { return passes ? static_cast<double>(caught) / passes : 0; }
};

// Every cell, in the order offsets within speeds within stiffnesses within feed-forward within
// forces. `progress`
// is called after each cell (done, total) from the calling thread's view.
std::vector<CatchCell> measure_catch_map(const SceneParameters& scene,
                                         const CatchMapOptions& options,
                                         const std::function<void(int, int)>& progress = {});

// One pass; true if it seated. Exposed for tests.
bool catch_pass(class SimulationCell& cell, const CatchMapOptions& options, double offset,
                double speed, double force, double stiffness, bool feed_forward, double direction,
                double run_up);

// CSV: offset_mm,speed_mm_s,force_n,stiffness_n_m,feed_forward,passes,caught,p_caught.
std::string catch_map_csv(const std::vector<CatchCell>& cells);

}  // namespace seek::sim
