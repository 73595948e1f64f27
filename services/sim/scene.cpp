#include "services/sim/scene.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace seek::sim {
namespace {

// Collects static geoms of the fixture in MJCF.
class Fixture {
 public:
  // A box with half sizes (hx, hy, hz), centred at (x, y, z), rotated by yaw about z and then
  // by pitch about its own y axis.
  void box(double x, double y, double z, double hx, double hy, double hz, double yaw = 0,
           double pitch = 0) {
    // Quaternion of Rz(yaw) * Ry(pitch).
    const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2), cp = std::cos(pitch / 2),
                 sp = std::sin(pitch / 2);
    out_ << "      <geom type=\"box\" pos=\"" << x << ' ' << y << ' ' << z << "\" size=\"" << hx
         << ' ' << hy << ' ' << hz << "\" quat=\"" << cy * cp << ' ' << -sy * sp << ' ' << cy * sp
         << ' ' << sy * cp << "\"/>\n";
    ++count_;
  }

  // A polygonal hole of apothem `radius` at (cx, cy), through a plate from z = 0 to -depth, its
  // ring reaching out to `reach` (so that it covers a square cell of half-side reach / sqrt 2),
  // with a conical edge of radial `width` and vertical `drop` (0: a sharp edge).
  void hole(double cx, double cy, double radius, double depth, double reach, double width,
            double drop, int segments) {
    const double half_angle = std::numbers::pi / segments;
    for (int i = 0; i < segments; ++i) {
      const double yaw = 2 * std::numbers::pi * i / segments;
      const double ux = std::cos(yaw), uy = std::sin(yaw);
      // Lower ring: from the hole's wall out, below the cone.
      const double top = drop > 0 ? -drop : 0.0;
      const double lower_half = (reach - radius) / 2;
      const double tangential = reach * std::tan(half_angle) * 1.05;
      const double lower_mid = radius + lower_half;
      box(cx + ux * lower_mid, cy + uy * lower_mid, (top - depth) / 2, lower_half, tangential,
          (top + depth) / 2, yaw);
      if (drop <= 0) continue;
      // Upper ring: outside the cone, up to the surface.
      const double upper_half = (reach - radius - width) / 2;
      const double upper_mid = radius + width + upper_half;
      box(cx + ux * upper_mid, cy + uy * upper_mid, -drop / 2, upper_half, tangential, drop / 2,
          yaw);
      // The cone: a box tilted so that its top face runs from (radius, -drop) to (radius + width,
      // 0).
      const double slope = std::atan2(drop, width);
      const double half_length = 0.5 * std::hypot(width, drop) * 1.1;
      const double thickness = 0.5 * std::min(width, drop);
      // Midpoint of the bevel, moved into the material along the face normal (-sin, cos).
      const double mid_r = radius + width / 2 + thickness * std::sin(slope);
      const double mid_z = -drop / 2 - thickness * std::cos(slope);
      const double edge_tangential = (radius + width) * std::tan(half_angle) * 1.05;
      box(cx + ux * mid_r, cy + uy * mid_r, mid_z, half_length, edge_tangential, thickness, yaw,
          -slope);
    }
    // The bottom of the hole.
    box(cx, cy, -depth - 0.0025, reach, reach, 0.0025);
  }

  // A plate from z = -thickness to 0 over [-outer, outer]^2 except square cells of half-side
  // `cell` centred at (x, 0) for each x in `centres` (ascending), where the holes' rings are.
  // Small cells keep every box's bounding sphere small, and MuJoCo tests a tool only against
  // the boxes whose spheres it touches: collision time grows with their overlap, not their count.
  void plate(std::initializer_list<double> centres, double cell, double outer, double thickness) {
    const double z = -thickness / 2, hz = thickness / 2;
    const double band = (outer - cell) / 2;
    box(0, cell + band, z, outer, band, hz);   // beyond the cells in +y
    box(0, -cell - band, z, outer, band, hz);  // and in -y
    double left = -outer;
    for (double x : centres) {
      const double gap = (x - cell - left) / 2;
      if (gap > 0) box(left + gap, 0, z, gap, cell, hz);
      left = x + cell;
    }
    const double gap = (outer - left) / 2;
    if (gap > 0) box(left + gap, 0, z, gap, cell, hz);
  }

  std::string xml() const { return out_.str(); }
  int count() const { return count_; }

 private:
  std::ostringstream out_;
  int count_ = 0;
};

// MuJoCo's friction loss is a soft constraint; stiff parameters make it stick below the friction
// force instead of creeping (static friction is what makes a weak spring stall, as on the LWR).
constexpr const char* kCrispFriction =
    "\" solreffriction=\"0.002 1\" solimpfriction=\"0.99 0.999 0.0001\"";

std::string tool_joints(const ToolParameters& tool) {
  std::ostringstream out;
  for (const char* axis : {"x", "y", "z"}) {
    out << "      <joint name=\"" << axis << "\" type=\"slide\" axis=\""
        << (axis[0] == 'x'   ? "1 0 0"
            : axis[0] == 'y' ? "0 1 0"
                             : "0 0 1")
        << "\" frictionloss=\"" << tool.joint_friction << "\" damping=\"" << tool.joint_damping
        << kCrispFriction << "/>\n";
  }
  out << "      <joint name=\"rz\" type=\"hinge\" axis=\"0 0 1\" frictionloss=\""
      << tool.joint_friction_rz << "\" damping=\"" << 0.01 * tool.joint_damping << kCrispFriction
      << "/>\n";
  out << "      <inertial pos=\"0 0 0.01\" mass=\"" << tool.mass << "\" diaginertia=\""
      << tool.inertia_z << ' ' << tool.inertia_z << ' ' << tool.inertia_z << "\"/>\n";
  return out.str();
}

std::string document(const SceneParameters& p, const std::string& fixture,
                     const std::string& tool) {
  // The fixture is built around its own origin and placed at the hole, turned by its angle.
  const double half_angle = p.hole_angle / 2;
  std::ostringstream out;
  out.precision(9);
  out << "<mujoco model=\"seek-" << (p.kind == SceneKind::kPeg ? "peg" : "socket") << "\">\n"
      << "  <compiler angle=\"radian\"/>\n"
      << "  <option timestep=\"" << p.timestep
      << "\" gravity=\"0 0 0\" cone=\"elliptic\" noslip_iterations=\"0\"/>\n"
      << "  <size njmax=\"2000\" nconmax=\"500\"/>\n"
      << "  <default>\n"
      << "    <geom friction=\"" << p.friction
      << " 0.005 0.0001\" solref=\"0.002 1\" solimp=\"0.95 0.99 0.0005\" "
         "condim=\"3\" margin=\"0\"/>\n"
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

}  // namespace

SceneKind parse_scene_kind(const std::string& name) {
  if (name == "peg") return SceneKind::kPeg;
  if (name == "socket") return SceneKind::kSocket;
  throw std::invalid_argument("scene '" + name + "' is not peg or socket");
}

Scene build_scene(const SceneParameters& p) {
  Scene scene;
  scene.hole = {p.hole_position.x(), p.hole_position.y(), p.hole_angle};
  std::ostringstream tool;
  tool.precision(9);
  tool << tool_joints(p.tool);
  Fixture fixture;

  if (p.kind == SceneKind::kPeg) {
    const PegParameters& g = p.peg;
    if (!(g.clearance > 0 && g.clearance < g.hole_radius))
      throw std::invalid_argument("peg clearance must be in (0, hole radius)");
    const double cell =
        g.hole_radius + g.chamfer + 0.003;  // half-side of the square the hole's ring covers
    fixture.hole(0, 0, g.hole_radius, g.hole_depth, cell * std::numbers::sqrt2, g.chamfer,
                 g.chamfer, g.segments);
    fixture.plate({0.0}, cell, 0.15, g.hole_depth);
    const double r = g.hole_radius - g.clearance;
    tool << "      <geom name=\"peg\" type=\"capsule\" fromto=\"0 0 " << r << " 0 0 "
         << g.peg_length << "\" size=\"" << r << "\"/>\n";
    scene.insertion_depth = g.insertion_depth;
    scene.hole_radius = g.hole_radius;
  } else {
    const SocketParameters& g = p.socket;
    const double half = g.pin_spacing / 2;
    const double radii[2] = {g.hole_radius_small, g.hole_radius_large};
    const double cell = std::min(half, g.hole_radius_large + g.valley_width + 0.003);
    for (int side = 0; side < 2; ++side) {
      fixture.hole(side == 0 ? -half : half, 0, radii[side], g.hole_depth,
                   cell * std::numbers::sqrt2, g.valley_width, g.valley_depth, g.segments);
    }
    fixture.plate({-half, half}, cell, 0.15, g.hole_depth);
    // The recess walls.
    const double wall = 0.01, z = g.recess_depth / 2;
    fixture.box(g.recess_half_x + wall, 0, z, wall, g.recess_half_y + 2 * wall, z);
    fixture.box(-g.recess_half_x - wall, 0, z, wall, g.recess_half_y + 2 * wall, z);
    fixture.box(0, g.recess_half_y + wall, z, g.recess_half_x, wall, z);
    fixture.box(0, -g.recess_half_y - wall, z, g.recess_half_x, wall, z);
    for (int side = 0; side < 2; ++side) {
      const double x = side == 0 ? -half : half;
      tool << "      <geom name=\"pin" << side << "\" type=\"capsule\" fromto=\"" << x << " 0 "
           << g.pin_radius << ' ' << x << " 0 " << g.pin_length << "\" size=\"" << g.pin_radius
           << "\"/>\n";
    }
    // The plug's body: a capsule across the pins (box-box contacts of a large flat face on the
    // coplanar boxes of the socket are unstable in MuJoCo; a capsule rests and slides cleanly).
    const double r = g.plug_half_z;
    tool << "      <geom name=\"body\" type=\"capsule\" fromto=\"" << -(g.plug_half_x - r) << " 0 "
         << g.pin_length + r << ' ' << g.plug_half_x - r << " 0 " << g.pin_length + r
         << "\" size=\"" << r << "\"/>\n";
    scene.insertion_depth = g.insertion_depth;
    scene.hole_radius = g.hole_radius_large;
    scene.pins = 2;
  }
  tool << "      <site name=\"tcp\" pos=\"0 0 0\" size=\"0.001\"/>\n";
  scene.mjcf = document(p, fixture.xml(), tool.str());
  scene.geoms = fixture.count();
  return scene;
}

}  // namespace seek::sim
