#pragma once
// A scripted blind teacher, as the paper's were (eyes closed, hand-guiding the robot in
// gravity-compensation mode). The robot has zero stiffness: only the teacher's hand moves it,
// against the arm's friction. The hand presses the tool onto the surface, moves straight to the
// teacher's guess of where the hole is (part of the way from the start, drifting as they go)
// and sweeps an Archimedean spiral around it, with tremor; on the socket it also turns the plug
// back and forth. When the tool dips under the hand (the felt edge of the hole), the teacher
// stops sweeping there and presses harder for a moment, as a person does who feels the hole;
// if it does not go in, they sweep on. It stops once the tool is seated. What the F/T sensor
// at the wrist reads (the environment's wrench on the tool) is recorded with the pose.

#include <Eigen/Core>
#include <cstdint>

#include "services/base/random.h"
#include "services/demonstration/demonstration.h"
#include "services/sim/cell.h"

namespace seek::sim {

struct TeacherOptions {
  double speed = 0.010;         // m/s along the spiral
  double pitch = 0.0015;        // m between loops: under twice the peg's catch radius
  double press_force = 12;      // N into the surface
  double felt_dip = 0.00015;    // m the tool sinks before the hand feels it
  double felt_press = 25;       // N pressed once the hole is felt
  double felt_hold = 1.0;       // s the hand holds still and presses before sweeping on
  double hand_stiffness = 500;  // N/m: a human arm's endpoint stiffness (Mussa-Ivaldi 1985)
  double hand_damping_ratio = 0.9;
  double hand_effort = 4.5;      // N pushed along the sweep: about the sliding friction it meets
  double belief_fraction = 0.5;  // how far from the start towards the hole the teacher guesses
  double belief_error = 0.003;   // m, std of the guess
  double tremor = 0.0002;        // m, std of the hand's jitter around its target
  double turn_amplitude = 0.12;  // rad (socket): back-and-forth about z
  double turn_period = 4.0;      // s
  double sample_period = 0.01;   // s between recorded samples
  double max_time = 400;         // s: give up
};

// The teacher's hand, step by step: the force it puts on the tool.
class Teacher {
 public:
  Teacher(const Scene& scene, const ToolVector& start, bool rotate, const TeacherOptions& options,
          std::uint64_t seed);

  // The hand's force (x, y, z, tz) at `time` s for the tool's pose and velocity; call once per
  // sample period or faster.
  ToolVector hand_force(const ToolVector& pose, const ToolVector& velocity, double time);
  // True once the tool has been seated for 0.3 s (call every `dt`).
  bool done(const ToolVector& pose, double dt);

 private:
  const Scene& scene_;
  TeacherOptions options_;
  Random random_;
  ToolVector start_;
  bool rotate_;
  double mass_;
  Eigen::Vector2d belief_;
  double angle_ = 0, radius_ = 0.001, next_update_ = 0, deep_time_ = 0;
  Eigen::Vector2d jitter_ = Eigen::Vector2d::Zero();
  static constexpr double kTurnLever = 0.05;  // m: the hand's grip about the tool axis
  Eigen::Vector2d approach_;                  // where the straight approach has got to
  double restart_radius_ = 0;                 // m: a spiral wider than this starts over
  Eigen::Vector2d last_target_;
  Eigen::Vector2d direction_ = Eigen::Vector2d::UnitX();  // of the sweep
  double felt_since_ = -1;  // s when the hand felt the hole and stopped; < 0: sweeping
  Eigen::Vector2d felt_at_ = Eigen::Vector2d::Zero();
};

struct DemonstrationResult {
  Demonstration demonstration;
  bool inserted = false;
  double time = 0;
};

// The worst-case start of teacher `index` of `count`, as in the paper: at the edge of the
// search area, around the target.
ToolVector teacher_start(const Scene& scene, int index, int count, bool socket, Random& random,
                         double height);

// Records one demonstration from `start` (x, y, z, rz); `rotate`: the teacher also turns about z.
DemonstrationResult demonstrate(SimulationCell& cell, const ToolVector& start, bool rotate,
                                const TeacherOptions& options, std::uint64_t seed);

}  // namespace seek::sim
