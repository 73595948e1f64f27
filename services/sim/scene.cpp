#include "services/sim/scene.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "services/sim/contact.h"

namespace seek::sim {
namespace {

// Contact groups: pins meet only the plate, the plug's body only the recess walls.
constexpr const char* kPinGroup = "contype=\"2\" conaffinity=\"2\"";
constexpr const char* kWallGroup = "contype=\"1\" conaffinity=\"1\"";

// MuJoCo's friction loss is a soft constraint; stiff parameters make it stick below the friction
// force instead of creeping (static friction is what makes a weak spring stall, as on the LWR).
constexpr const char* kCrispFriction =
    "solreffriction=\"0.001 1\" solimpfriction=\"0.99 0.999 0.0001\"";

std::string user_values(const std::vector<double>& values) {
  std::ostringstream out;
  out.precision(12);
  for (int i = 0; i < contact::kUserValues; ++i) {
    if (i) out << ' ';
    out << (i < static_cast<int>(values.size()) ? values[static_cast<std::size_t>(i)] : 0.0);
  }
  return out.str();
}

// The plate: one geom whose shape is its holes (contact.h). Its size only bounds it for
// MuJoCo's broad phase; it is not drawn.
std::string plate(const std::vector<contact::Hole>& holes) {
  std::vector<double> user{contact::kPlateTag, static_cast<double>(holes.size())};
  for (const contact::Hole& h : holes) {
    user.insert(user.end(), {h.x, h.y, h.radius, h.width, h.drop, h.depth});
  }
  return "      <geom name=\"plate\" type=\"ellipsoid\" size=\"0.3 0.3 0.3\" rgba=\"0 0 0 0\" " +
         std::string(kPinGroup) + " user=\"" + user_values(user) + "\"/>\n";
}

std::string pin(const char* name, double x, double radius, double chamfer, double length) {
  std::ostringstream out;
  out.precision(12);
  out << "      <geom name=\"" << name << "\" type=\"cylinder\" pos=\"" << x << " 0 " << length / 2
      << "\" size=\"" << radius << ' ' << length / 2 << "\" " << kPinGroup << " user=\""
      << user_values({contact::kPinTag, chamfer}) << "\"/>\n";
  return out.str();
}

std::string box(double x, double y, double z, double hx, double hy, double hz) {
  std::ostringstream out;
  out.precision(12);
  out << "      <geom type=\"box\" pos=\"" << x << ' ' << y << ' ' << z << "\" size=\"" << hx << ' '
      << hy << ' ' << hz << "\" " << kWallGroup << "/>\n";
  return out.str();
}

std::string tool_joints(const ToolParameters& tool) {
  std::ostringstream out;
  out.precision(12);
  const char* axes[6][3] = {{"x", "slide", "1 0 0"},  {"y", "slide", "0 1 0"},
                            {"z", "slide", "0 0 1"},  {"rz", "hinge", "0 0 1"},
                            {"rx", "hinge", "1 0 0"}, {"ry", "hinge", "0 1 0"}};
  for (int i = 0; i < 6; ++i) {
    const bool translation = i < 3;
    out << "      <joint name=\"" << axes[i][0] << "\" type=\"" << axes[i][1] << "\" axis=\""
        << axes[i][2] << "\" frictionloss=\""
        << (translation ? tool.static_friction : tool.static_friction_rz) << "\" damping=\""
        << (translation ? tool.viscous_friction : 0.01 * tool.viscous_friction) << "\" "
        << kCrispFriction << "/>\n";
  }
  out << "      <inertial pos=\"0 0 0\" mass=\"" << tool.mass << "\" diaginertia=\""
      << tool.inertia_tilt << ' ' << tool.inertia_tilt << ' ' << tool.inertia_z << "\"/>\n";
  return out.str();
}

std::string document(const SceneParameters& p, const std::string& fixture,
                     const std::string& tool) {
  // The fixture is built around its own origin and placed at the hole, turned by its angle.
  const double half_angle = p.hole_angle / 2;
  const SolverParameters& s = p.solver;
  std::ostringstream out;
  out.precision(12);
  out << "<mujoco model=\"seek-" << (p.kind == SceneKind::kPeg ? "peg" : "socket") << "\">\n"
      << "  <compiler angle=\"radian\"/>\n"
      << "  <option timestep=\"" << s.timestep << "\" iterations=\"" << s.iterations
      << "\" gravity=\"0 0 0\" cone=\"elliptic\" solver=\"Newton\"/>\n"
      << "  <size njmax=\"500\" nconmax=\"100\" nuser_geom=\"" << contact::kUserValues << "\"/>\n"
      << "  <default>\n"
      << "    <geom friction=\"" << p.friction << " 0.005 0.0001\" solref=\"" << s.time_constant
      << " 1\" solimp=\"" << s.impedance_low << ' ' << s.impedance_high << ' ' << s.impedance_width
      << "\" condim=\"3\" margin=\"0\"/>\n"
      << "  </default>\n"
      << "  <worldbody>\n"
      << "    <body name=\"fixture\" pos=\"" << p.hole_position.x() << ' ' << p.hole_position.y()
      << " 0\" quat=\"" << std::cos(half_angle) << " 0 0 " << std::sin(half_angle) << "\">\n"
      << fixture << "    </body>\n"
      << "    <body name=\"tool\" pos=\"0 0 0\">\n"
      << tool << "    </body>\n"
      << "  </worldbody>\n"
      << "</mujoco>\n";
  return out.str();
}

void require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument(what);
}

std::string mm(double metres) {
  std::ostringstream out;
  out << metres * 1000 << " mm";
  return out.str();
}

PegParameters peg_geometry(double hole_radius, double hole_chamfer) {
  PegParameters g;
  g.hole_radius = hole_radius;
  g.hole_chamfer = hole_chamfer;
  return g;
}

}  // namespace

const std::vector<PegPart>& peg_parts() {
  static const std::vector<PegPart> parts = {
      {"h9-d9", "loose running fit, 0.10 mm diametral clearance, 0.5 mm x 45 deg hole chamfer",
       "ISO 286-2 H9/d9 at 10 mm: 0.040-0.112 mm clearance (0.10 at its loose end); edge "
       "breaks 0.3 mm (peg) and 0.5 mm (hole), ISO 13715",
       peg_geometry(0.00505, 0.0005), 0.3},
      {"h7-g6", "locating fit, 0.02 mm diametral clearance, the same edge breaks",
       "ISO 286-2 H7/g6 at 10 mm: 0.005-0.029 mm clearance (0.02 mid-range); the sliding fit "
       "of a locating pin",
       peg_geometry(0.00501, 0.0005), 0.3},
      {"lead-in", "generous lead-in, 1.0 mm x 45 deg countersink, 0.10 mm clearance",
       "a 1 mm x 45 deg lead-in chamfer, as design-for-assembly guides ask of insertions "
       "(Boothroyd, Dewhurst, Knight, Product Design for Manufacture and Assembly, ch. 3); "
       "H9/d9 clearance",
       peg_geometry(0.00505, 0.001), 0.3},
  };
  return parts;
}

const PegPart& peg_part(const std::string& name) {
  std::string known;
  for (const PegPart& p : peg_parts()) {
    if (p.name == name) return p;
    known += (known.empty() ? "" : ", ") + std::string(p.name);
  }
  throw std::invalid_argument("--part: '" + name + "' is not a declared part; expected one of " +
                              known);
}

SceneKind parse_scene_kind(const std::string& name) {
  if (name == "peg") return SceneKind::kPeg;
  if (name == "socket") return SceneKind::kSocket;
  throw std::invalid_argument("scene '" + name + "' is not peg or socket");
}

Scene build_scene(const SceneParameters& p) {
  require(p.tool.static_friction >= p.tool.sliding_friction && p.tool.sliding_friction >= 0,
          "--sliding-friction: must lie in 0..--static-friction (static friction is at least "
          "the sliding friction)");
  require(p.tool.mass > 0 && p.tool.stribeck_velocity > 0 && p.tool.rest_velocity > 0,
          "tool: mass, Stribeck velocity and rest velocity must be positive");
  require(p.solver.timestep > 0 && p.solver.time_constant >= 2 * p.solver.timestep,
          "solver: the contact time constant must be at least two timesteps");
  require(p.friction >= 0 && p.friction <= 2,
          "--friction: must lie in 0..2 (a Coulomb coefficient; steel on steel is 0.1-0.8)");
  Scene scene;
  scene.hole = {p.hole_position.x(), p.hole_position.y(), p.hole_angle};
  scene.home = {p.hole_position.x(), p.hole_position.y(), 0.05, p.hole_angle};
  scene.tool = p.tool;
  std::string fixture, tool = tool_joints(p.tool);

  if (p.kind == SceneKind::kPeg) {
    const PegParameters& g = p.peg;
    require(g.peg_radius > 0, "--peg-radius: must be positive");
    require(g.hole_radius > g.peg_radius,
            "--hole-radius: " + mm(g.hole_radius) + " leaves no clearance around the " +
                mm(g.peg_radius) + " peg radius; the hole must be larger than the peg");
    require(g.peg_chamfer >= 0 && g.peg_chamfer < g.peg_radius,
            "--peg-chamfer: " + mm(g.peg_chamfer) + " must lie in 0 up to the peg radius " +
                mm(g.peg_radius) + " (a chamfer cannot be wider than the peg's end)");
    // The plate is cut around the hole; its chamfer may not reach beyond the plate's
    // neighbourhood that the contact model holds (the peg's diameter again around the bore).
    require(g.hole_chamfer >= 0 && g.hole_chamfer < g.peg_radius,
            "--hole-chamfer: " + mm(g.hole_chamfer) + " must lie in 0 up to " + mm(g.peg_radius) +
                " (a chamfer wider than the wall around the hole)");
    require(g.hole_chamfer < g.hole_depth, "--hole-chamfer: " + mm(g.hole_chamfer) +
                                               " is deeper than the hole (" + mm(g.hole_depth) +
                                               ")");
    require(g.engagement_depth > 0 && g.engagement_depth < g.hole_depth,
            "--engagement-depth: " + mm(g.engagement_depth) +
                " must be positive and less "
                "than the hole's depth " +
                mm(g.hole_depth) + ", or the peg can never seat");
    require(g.engagement_depth < g.peg_length, "--engagement-depth: " + mm(g.engagement_depth) +
                                                   " must be less than the peg's "
                                                   "length " +
                                                   mm(g.peg_length));
    fixture = plate({{0, 0, g.hole_radius, g.hole_chamfer, g.hole_chamfer, g.hole_depth}});
    tool += pin("peg", 0, g.peg_radius, g.peg_chamfer, g.peg_length);
    scene.engagement_depth = g.engagement_depth;
    scene.hole_radius = g.hole_radius;
    scene.catch_radius = g.hole_radius + g.hole_chamfer - (g.peg_radius - g.peg_chamfer);
    scene.entry_depth = g.hole_chamfer + g.peg_chamfer;
    scene.part = p.part;
  } else {
    const SocketParameters& g = p.socket;
    require(g.hole_radius_small > g.pin_radius && g.hole_radius_large >= g.hole_radius_small,
            "socket: the holes must be larger than the pins, the second no smaller");
    require(g.valley_width >= 0 && 2 * (g.hole_radius_large + g.valley_width) < g.pin_spacing,
            "--valley-width: " + mm(g.valley_width) +
                " makes the two holes' valleys meet between the pins (" + mm(g.pin_spacing) +
                " apart); the wall between them would vanish");
    require(g.valley_depth >= 0 && g.valley_depth < g.hole_depth,
            "--valley-depth: must lie in 0 up to the holes' depth " + mm(g.hole_depth));
    require(g.engagement_depth > 0 && g.engagement_depth < g.hole_depth,
            "--engagement-depth: " + mm(g.engagement_depth) +
                " must be positive and less than the socket holes' depth " + mm(g.hole_depth) +
                ", or the plug can never seat");
    require(g.hole_depth < g.pin_length, "socket: the holes (" + mm(g.hole_depth) +
                                             ") must be shallower than the pins are "
                                             "long (" +
                                             mm(g.pin_length) +
                                             "), so the pins bottom out before the plug's body");
    const double half = g.pin_spacing / 2;
    fixture = plate({{-half, 0, g.hole_radius_small, g.valley_width, g.valley_depth, g.hole_depth},
                     {half, 0, g.hole_radius_large, g.valley_width, g.valley_depth, g.hole_depth}});
    // The recess walls.
    const double wall = 0.01, z = g.recess_depth / 2;
    fixture += box(g.recess_half_x + wall, 0, z, wall, g.recess_half_y + 2 * wall, z);
    fixture += box(-g.recess_half_x - wall, 0, z, wall, g.recess_half_y + 2 * wall, z);
    fixture += box(0, g.recess_half_y + wall, z, g.recess_half_x, wall, z);
    fixture += box(0, -g.recess_half_y - wall, z, g.recess_half_x, wall, z);
    tool += pin("pin0", -half, g.pin_radius, g.pin_chamfer, g.pin_length);
    tool += pin("pin1", half, g.pin_radius, g.pin_chamfer, g.pin_length);
    // The plug's body: a capsule across the pins, which meets the recess walls.
    const double r = g.plug_half_z;
    std::ostringstream body;
    body.precision(12);
    body << "      <geom name=\"body\" type=\"capsule\" fromto=\"" << -(g.plug_half_x - r) << " 0 "
         << g.pin_length + r << ' ' << g.plug_half_x - r << " 0 " << g.pin_length + r
         << "\" size=\"" << r << "\" " << kWallGroup << "/>\n";
    tool += body.str();
    scene.engagement_depth = g.engagement_depth;
    scene.hole_radius = g.hole_radius_large;
    scene.catch_radius = g.hole_radius_small + g.valley_width - (g.pin_radius - g.pin_chamfer);
    scene.entry_depth = g.valley_depth + g.pin_chamfer;
    scene.pins = 2;
    scene.part = "europlug";
  }
  tool += "      <site name=\"tcp\" pos=\"0 0 0\" size=\"0.001\"/>\n";
  scene.mjcf = document(p, fixture, tool);
  return scene;
}

}  // namespace seek::sim
