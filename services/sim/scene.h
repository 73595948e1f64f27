#pragma once
// The simulated cells, generated as MJCF from parameters: the paper's 2-D peg-in-hole and 3-D
// Europlug-in-socket. World frame: z up, the contact surface at z = 0. The tool is one body on
// six joints: slides x, y, z and a hinge about z, whose positions are the tool centre point
// (TCP) and its angle, then hinges about the tool's x and y through the TCP (the tilt the
// wrist's rotational compliance allows). The TCP is the peg's tip face, or the midpoint of the
// plug's pin tips. Gravity is off: the KRC compensates it.
//
// Round pins and chamfered round holes are exact solids of revolution (contact.h); the socket's
// recess walls are boxes. Every dimension and robot parameter names its source in
// services/sim/README.md.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace seek::sim {

enum class SceneKind { kPeg, kSocket };

// The LWR4+ under Cartesian impedance control, as the tool feels it.
struct ToolParameters {
  double mass = 2.5;            // kg: apparent Cartesian mass at the tool
  double inertia_z = 0.002;     // kg m^2 about the tool axis
  double inertia_tilt = 0.005;  // kg m^2 about the tilt axes through the TCP
  // Cartesian friction of the arm (joint friction seen at the tool) on the translation as a
  // whole: opposing the tool's velocity while it slides, static friction above sliding
  // friction, falling from one to the other over the Stribeck velocity; at rest each axis sticks
  // up to the static friction (a friction the wrist's F/T sensor does not see). cell.cpp.
  double static_friction = 3.0;       // N
  double sliding_friction = 1.5;      // N
  double stribeck_velocity = 0.002;   // m/s
  double rest_velocity = 0.0002;      // m/s below which the arm's joints count as stuck
  double viscous_friction = 30.0;     // N s/m
  double static_friction_rz = 0.05;   // Nm, about z and each tilt axis
  double sliding_friction_rz = 0.03;  // Nm
};

struct PegParameters {
  double peg_radius = 0.005;        // m: a 10 mm peg
  double hole_radius = 0.00505;     // m: 0.1 mm diametral clearance
  double peg_chamfer = 0.0003;      // m, 45-degree chamfer of the peg's tip edge
  double hole_chamfer = 0.0005;     // m, 45-degree chamfer of the hole's edge
  double hole_depth = 0.025;        // m
  double engagement_depth = 0.010;  // m below the surface that counts as seated
  double peg_length = 0.040;        // m
};

struct SocketParameters {
  double pin_radius = 0.002;          // m (Europlug: 4 mm pins)
  double pin_chamfer = 0.0005;        // m, the pins' tip edge
  double pin_spacing = 0.019;         // m between pin axes
  double pin_length = 0.019;          // m
  double hole_radius_small = 0.0024;  // m
  double hole_radius_large = 0.0026;  // one hole is slightly larger, as in the paper's socket
  double valley_width = 0.003;        // m: radial extent of the indentation around each hole
  double valley_depth = 0.0015;       // m
  double hole_depth = 0.018;          // m: the pins bottom out 1 mm before the plug's body lands
  double engagement_depth = 0.010;    // m: the Europlug's insulating sleeves are inside
  double recess_half_x = 0.026;       // m: inner half-size of the recess bounding the search
  double recess_half_y = 0.019;
  double recess_depth = 0.025;
  double plug_half_x = 0.0165;  // m: the plug body above the pins (a capsule of radius plug_half_z)
  double plug_half_z = 0.004;
};

// MuJoCo's contact solver (http://mujoco.org/book/modeling.html#Solver): stiff enough that
// penetration stays far below the clearance, damped critically so that an impact does not ring.
struct SolverParameters {
  double timestep = 0.001;       // s: one physics step per 1 ms FRI period
  double time_constant = 0.002;  // s, solref[0] (at least two timesteps)
  double impedance_low = 0.99;   // solimp[0..2]: constraint impedance
  double impedance_high = 0.999;
  double impedance_width = 0.0001;  // m
  int iterations = 50;
};

// A peg-in-hole part as a declared parameter: its geometry and its contact friction, with
// where they come from (services/sim/README.md "The parts" has the table).
struct PegPart {
  const char* name;
  const char* description;
  const char* source;
  PegParameters geometry;
  double friction;
};
// h9-d9 (the default and the paper tables' part), h7-g6, lead-in.
const std::vector<PegPart>& peg_parts();
// The part of that name; std::invalid_argument naming the known ones otherwise.
const PegPart& peg_part(const std::string& name);

struct SceneParameters {
  SceneKind kind = SceneKind::kPeg;
  std::string part = "h9-d9";  // the peg part's name (the socket is always the Europlug)
  Eigen::Vector2d hole_position{0.0, 0.0};  // m, world x-y of the hole (socket: its centre)
  double hole_angle = 0.0;                  // rad, the socket's orientation about z
  double friction = 0.3;                    // Coulomb friction between tool and fixture
  ToolParameters tool;
  SolverParameters solver;
  PegParameters peg;
  SocketParameters socket;
};

struct Scene {
  std::string mjcf;
  double engagement_depth = 0;  // m below the surface that counts as seated
  double hole_radius = 0;       // m (socket: the larger hole)
  // m: a start whose axis lies this close to the hole's drops straight in (the pin's tip face
  // inside the chamfer's rim; socket: the larger hole's).
  double catch_radius = 0;
  // m below the surface at which the tip is past the chamfers and inside the bore.
  double entry_depth = 0;
  Eigen::Vector3d hole{0, 0, 0};  // x, y, angle of the target
  int pins = 0;                   // 0: a peg; 2: the Europlug's pins
  // Where the arm is when the cell starts: parked 50 mm above the target (x, y, z, rz). The
  // first measurement reports it, and the program moves from it to the first start.
  Eigen::Vector4d home{0, 0, 0.05, 0};
  ToolParameters tool;
  std::string part;  // the part's name ("europlug" for the socket)
};

// Builds the scene; std::invalid_argument naming the field and the reason when the part
// cannot be built (no clearance, a chamfer wider than the wall it is cut into, an engagement
// deeper than the hole or the pin, ...).
Scene build_scene(const SceneParameters& parameters);

// Parses "peg" or "socket"; throws std::invalid_argument otherwise.
SceneKind parse_scene_kind(const std::string& name);

}  // namespace seek::sim
