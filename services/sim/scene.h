#pragma once
// The simulated cells, generated as MJCF from parameters: the paper's 2-D peg-in-hole and 3-D
// Europlug-in-socket. World frame: z up, the contact surface at z = 0. The tool is one body on
// four joints (slides x, y, z and a hinge about z) whose positions are the tool centre point
// (TCP) and its angle: the TCP is the peg's tip, or the midpoint of the plug's pin tips.
// Rotations about x and y are fixed, as in the paper. Gravity is off: the KRC compensates it.
//
// A round hole is a ring of box segments around a regular polygon whose apothem is the hole
// radius; a chamfer (peg) or a valley-shaped indentation (socket) is a second ring of tilted
// boxes forming a cone at the hole's edge.

#include <Eigen/Core>
#include <string>

namespace seek::sim {

enum class SceneKind { kPeg, kSocket };

struct ToolParameters {
  double mass = 0.5;                // kg (the effective mass the impedance law moves)
  double inertia_z = 2e-4;          // kg m^2 about the tool axis
  double joint_friction = 1.0;      // N: Coulomb friction of each translation (the paper's slip)
  double joint_friction_rz = 0.01;  // Nm about z
  double joint_damping = 0.5;       // N s/m of each translation
};

struct PegParameters {
  double hole_radius = 0.005;      // m
  double clearance = 0.0003;       // m: the peg radius is hole_radius - clearance
  double hole_depth = 0.02;        // m
  double chamfer = 0.0005;         // m, 45 degree bevel at the hole's edge; 0 = sharp
  double insertion_depth = 0.005;  // m the tip must sink below the surface for success
  double peg_length = 0.025;       // m
  int segments = 16;
};

struct SocketParameters {
  double pin_radius = 0.002;   // m (Europlug: 4 mm pins)
  double pin_spacing = 0.019;  // m between pin axes
  double pin_length = 0.019;   // m
  double hole_radius_small = 0.0024;
  double hole_radius_large = 0.0028;  // one hole is slightly larger, as in the paper's socket
  double valley_width = 0.003;        // m: radial extent of the indentation around each hole
  double valley_depth = 0.0015;       // m
  double hole_depth = 0.025;          // deeper than the pins: the plug's face rests on the socket
  double recess_half_x = 0.026;  // m: inner half-size of the recess whose walls bound the search
  double recess_half_y = 0.019;
  double recess_depth = 0.012;
  double plug_half_x = 0.0165;  // m: the plug body above the pins (a capsule of radius plug_half_z)
  double plug_half_z = 0.004;
  double insertion_depth = 0.005;
  int segments = 16;
};

struct SceneParameters {
  SceneKind kind = SceneKind::kPeg;
  Eigen::Vector2d hole_position{0.0, 0.0};  // m, world x-y of the hole (socket: its centre)
  double hole_angle = 0.0;                  // rad, the socket's orientation about z
  double friction = 0.3;                    // sliding friction between tool and fixture
  double timestep = 0.001;                  // s, physics
  ToolParameters tool;
  PegParameters peg;
  SocketParameters socket;
};

struct Scene {
  std::string mjcf;
  double insertion_depth = 0;     // m below the surface that counts as inserted
  double hole_radius = 0;         // m (socket: the larger hole)
  Eigen::Vector3d hole{0, 0, 0};  // x, y, angle of the target
  int pins = 0;                   // 0: a peg; 2: the Europlug's pins
  int geoms = 0;
};

Scene build_scene(const SceneParameters& parameters);

// Parses "peg" or "socket"; throws std::invalid_argument otherwise.
SceneKind parse_scene_kind(const std::string& name);

}  // namespace seek::sim
